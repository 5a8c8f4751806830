//! Row-per-line CSV files (stats.csv, probes.csv): header first, every row written whole.

use crate::error::OutputError;
use std::io::Write;
use std::path::{Path, PathBuf};

pub struct CsvFile {
    path: PathBuf,
    file: std::io::BufWriter<std::fs::File>,
    pub rows: u64,
}

impl CsvFile {
    /// A new file with `header`; with `keep_rows = Some(n)` (resume) an existing file keeps its
    /// header and first n rows and later rows are dropped.
    pub fn open(
        path: &Path,
        header: &[String],
        keep_rows: Option<u64>,
    ) -> Result<CsvFile, OutputError> {
        let head = header.join(",");
        let mut lines = vec![head.clone()];
        if let Some(n) = keep_rows {
            let text = std::fs::read_to_string(path).map_err(OutputError::io(path))?;
            let mut it = text.lines();
            if it.next() != Some(head.as_str()) {
                return Err(OutputError::Checkpoint {
                    path: path.to_path_buf(),
                    reason: "its columns differ from this scene's; cannot resume into it".into(),
                });
            }
            lines.extend(it.take(n as usize).map(str::to_string));
            if (lines.len() as u64) < n + 1 {
                return Err(OutputError::Checkpoint {
                    path: path.to_path_buf(),
                    reason: format!("has fewer rows than the checkpoint recorded ({n})"),
                });
            }
        }
        let mut text = lines.join("\n");
        text.push('\n');
        super::write_atomic(path, text.as_bytes())?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(OutputError::io(path))?;
        Ok(CsvFile {
            path: path.to_path_buf(),
            file: std::io::BufWriter::new(file),
            rows: keep_rows.unwrap_or(0),
        })
    }

    pub fn row(&mut self, values: &[String]) -> Result<(), OutputError> {
        let mut line = values.join(",");
        line.push('\n');
        self.file
            .write_all(line.as_bytes())
            .map_err(OutputError::io(&self.path))?;
        self.rows += 1;
        Ok(())
    }

    pub fn flush(&mut self) -> Result<(), OutputError> {
        self.file.flush().map_err(OutputError::io(&self.path))
    }
}

/// A number as CSV text: shortest round-trip form.
pub fn num(x: f64) -> String {
    format!("{x}")
}

/// A simulated time (s) without the noise of a sum of steps in binary floating point (0.056,
/// not 0.055999999999999994): nine decimals where they hold it to 1e-12 relative, else every
/// digit (steps below a nanosecond).
pub fn time(t: f64) -> String {
    let s = format!("{t:.9}");
    let short = s.trim_end_matches('0').trim_end_matches('.');
    match short.parse::<f64>() {
        Ok(v) if (v - t).abs() <= 1e-12 * t.abs().max(1.0) => short.to_string(),
        _ => num(t),
    }
}
