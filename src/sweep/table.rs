//! The sweep's results gathered from its run folders: one CSV row per point (its parameters,
//! how its run ended, the chosen stats.csv and probes.csv columns of the last row, copied as
//! written) and one montage of the runs' last frames, labelled with each point's values.

use super::{point, Point, Sweep, MONTAGE, TABLE};
use crate::error::{Error, OutputError};
use crate::gpu::GpuContext;
use crate::render::{montage, write_png, SavedRun};
use image::RgbaImage;
use std::path::{Path, PathBuf};

/// The table as CSV text: `point, folder`, the axis keys, `status, steps, time_s, wall_s`, the
/// stats and probe columns, `diagnosis`. Status is the run's (completed, unstable), or
/// `interrupted` (stats.csv without run.json), `failed` (the run did not start: its log's last
/// line as the diagnosis), `stale` (a run.json of other settings) or `not run`.
pub fn table(sweep: &Sweep, dir: &Path) -> String {
    let probes = probe_columns(sweep);
    let mut header: Vec<String> = vec!["point".into(), "folder".into()];
    header.extend(sweep.axes.iter().map(|a| a.key.clone()));
    header.extend(["status", "steps", "time_s", "wall_s"].map(String::from));
    header.extend(sweep.table.stats.iter().cloned());
    header.extend(probes.iter().cloned());
    header.push("diagnosis".into());
    let mut lines = vec![header
        .iter()
        .map(|h| field(h))
        .collect::<Vec<_>>()
        .join(",")];
    for p in &sweep.points {
        lines.push(row(sweep, dir, p, &probes).join(","));
    }
    let mut text = lines.join("\n");
    text.push('\n');
    text
}

/// Writes DIR/sweep.csv (whole or not at all) and returns its path.
pub fn write_table(sweep: &Sweep, dir: &Path) -> Result<PathBuf, OutputError> {
    let path = dir.join(TABLE);
    crate::output::write_atomic(&path, table(sweep, dir).as_bytes())?;
    Ok(path)
}

/// The probe columns: the table's, else every probe of the first point's scene (set when the
/// sweep was loaded).
fn probe_columns(sweep: &Sweep) -> Vec<String> {
    sweep.table.probes.clone().unwrap_or_default()
}

fn row(sweep: &Sweep, dir: &Path, p: &Point, probes: &[String]) -> Vec<String> {
    let run = point::folder(dir, p);
    let json = point::run_json(dir, p);
    let stats = last_row(&run.join("stats.csv"));
    let probe_row = last_row(&run.join("probes.csv"));
    let number = |v: &serde_json::Value| {
        if v.is_null() {
            String::new()
        } else {
            v.to_string()
        }
    };
    let (status, steps, time, wall, diagnosis) = match &json {
        Some(j) if point::is_this_points(sweep, p, j) => {
            let s = &j["summary"];
            (
                s["status"].as_str().unwrap_or("unknown").to_string(),
                number(&s["steps"]),
                number(&s["time"]),
                number(&s["wall_s"]),
                s["diagnosis"].as_str().unwrap_or("").to_string(),
            )
        }
        Some(_) => (
            "stale".into(),
            String::new(),
            String::new(),
            String::new(),
            "the folder holds a run of other settings, or of the base scene before an edit; \
             run the sweep again"
                .into(),
        ),
        None if stats.is_some() => {
            let (h, r) = stats.as_ref().expect("checked");
            let at = |c: &str| column(h, r, c);
            (
                "interrupted".into(),
                at("step"),
                at("time_s"),
                String::new(),
                String::new(),
            )
        }
        None => match last_line(&run.join("sweep.log")) {
            Some(line) => (
                "failed".into(),
                String::new(),
                String::new(),
                String::new(),
                line,
            ),
            None => (
                "not run".into(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
            ),
        },
    };
    let current = matches!(status.as_str(), "completed" | "unstable" | "interrupted");
    let mut cells = vec![p.index.to_string(), field(&p.folder)];
    cells.extend(
        sweep
            .axes
            .iter()
            .zip(&p.values)
            .map(|(a, v)| field(&a.shown[a.values.iter().position(|x| x == v).unwrap_or(0)])),
    );
    cells.extend([field(&status), steps, time, wall]);
    let pick = |rows: &Option<(Vec<String>, Vec<String>)>, c: &str| match rows {
        Some((h, r)) if current => column(h, r, c),
        _ => String::new(),
    };
    for c in &sweep.table.stats {
        cells.push(pick(&stats, c));
    }
    for c in probes {
        cells.push(pick(&probe_row, c));
    }
    cells.push(field(&diagnosis));
    cells
}

/// The last line of a point's log, where a run that could not start says why.
fn last_line(path: &Path) -> Option<String> {
    let text = std::fs::read_to_string(path).ok()?;
    text.lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .map(|l| l.trim().to_string())
}

/// The header and the last row of a CSV file, if it has a row.
fn last_row(path: &Path) -> Option<(Vec<String>, Vec<String>)> {
    let text = std::fs::read_to_string(path).ok()?;
    let mut lines = text.lines().filter(|l| !l.is_empty());
    let header = lines.next()?.split(',').map(String::from).collect();
    let last = lines.next_back()?.split(',').map(String::from).collect();
    Some((header, last))
}

fn column(header: &[String], row: &[String], name: &str) -> String {
    header
        .iter()
        .position(|h| h == name)
        .and_then(|i| row.get(i).cloned())
        .unwrap_or_default()
}

/// A CSV field, quoted where it holds a comma, a quote or a line break.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\"").replace('\n', " "))
    } else {
        s.to_string()
    }
}

/// The last frame of each point's run in one picture, labelled with its values; a point
/// without frames gets an empty tile that says so.
pub fn montage_image(ctx: &GpuContext, sweep: &Sweep, dir: &Path) -> Result<RgbaImage, Error> {
    let [w, h] = sweep.montage.size;
    let mut overrides = sweep.montage.set.clone();
    overrides.push(format!("render.size=[{w},{h}]"));
    let mut tiles = Vec::new();
    let mut background = [1.0; 3];
    for p in &sweep.points {
        let run_dir = point::folder(dir, p);
        let has_frames = run_dir
            .join("frames")
            .join(crate::output::vtk::FRAMES_COLLECTION)
            .is_file()
            && run_dir.join("run.json").is_file();
        let tile = match has_frames.then(|| SavedRun::open(&run_dir, &overrides)) {
            Some(run) => {
                let run = run?;
                background = run.scene.render.background;
                let mut renderer = run.renderer(ctx)?;
                let boundary = run.boundary(ctx, &renderer)?;
                let last = run.frames.len() - 1;
                (
                    run.render(ctx, &mut renderer, boundary.as_ref(), last)?,
                    p.label.clone(),
                )
            }
            None => (
                RgbaImage::from_pixel(w, h, image::Rgba([255, 255, 255, 255])),
                format!("{}: no frames", p.label),
            ),
        };
        tiles.push(tile);
    }
    Ok(montage(&tiles, sweep.columns(), background))
}

/// Writes DIR/montage.png and returns its path.
pub fn write_montage(ctx: &GpuContext, sweep: &Sweep, dir: &Path) -> Result<PathBuf, Error> {
    let path = dir.join(MONTAGE);
    write_png(&path, &montage_image(ctx, sweep, dir)?)?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_with_commas_or_quotes_are_quoted() {
        assert_eq!(field("a"), "a");
        assert_eq!(field("a,b"), "\"a,b\"");
        assert_eq!(field("say \"x\""), "\"say \"\"x\"\"\"");
    }
}
