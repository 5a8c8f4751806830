//! `smelt sweep` as a user runs it: bad sweep files refused before any run, a 2 x 2 study run
//! locally (table, montage, a second call that skips what is done, an interrupted point
//! resumed), and the same study as a Slurm job array on a real Slurm, gathered into the same
//! table. The Slurm part needs `sbatch` and a running cluster (.ci/slurm-localhost starts a
//! one-node one); without them it says so and skips, unless SMELT_REQUIRE_SLURM is set.

mod common;

use smelt::sweep::Sweep;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

fn smelt(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_smelt"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(args: &[&str]) -> String {
    let out = smelt(args);
    assert!(
        out.status.success(),
        "smelt {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A sweep file beside a fresh folder; `body` follows the scene line.
fn sweep_file(name: &str, body: &str) -> PathBuf {
    let dir = common::temp_dir(name);
    let scene = common::repo_file("scenes/validation/dam_break_2d.toml");
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(
        &path,
        format!("scene = {:?}\n{body}", scene.display().to_string()),
    )
    .unwrap();
    path
}

fn load_error(name: &str, body: &str) -> String {
    Sweep::load(&sweep_file(name, body))
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_sweep_files_are_refused_before_any_run() {
    let axis = "[[axis]]\nkey = \"particle_radius\"\n";
    let e = load_error("unknown_key", &format!("{axis}valus = [0.02]\n"));
    assert!(
        e.contains("line 4") && e.contains("unknown field `valus`"),
        "{e}"
    );
    let e = load_error("empty_axis", &format!("{axis}values = []\n"));
    assert!(
        e.contains("axis[0].values") && e.contains("at least one value"),
        "{e}"
    );
    let e = load_error("no_axis", "until = 0.1\n");
    assert!(e.contains("at least one [[axis]]"), "{e}");
    let e = load_error(
        "two_ways",
        &format!("{axis}values = [0.02]\nlin = {{ from = 0.01, to = 0.02, count = 2 }}\n"),
    );
    assert!(e.contains("exactly one of values, lin and log"), "{e}");
    // the scene refuses the value at one point: the point and the key are named
    let e = load_error(
        "bad_point",
        &format!("{axis}label = \"R\"\nvalues = [0.04, -1.0]\n"),
    );
    assert!(
        e.contains("point 1 (R=-1.0)")
            && e.contains("key `particle_radius`")
            && e.contains("set in the sweep by particle_radius=-1.0"),
        "{e}"
    );
    let e = load_error(
        "bad_key",
        "[[axis]]\nkey = \"pressure.max_iteration\"\nvalues = [10]\n",
    );
    assert!(
        e.contains("point 0")
            && e.contains("axis[0].key `pressure.max_iteration`")
            && e.contains("unknown field `max_iteration`"),
        "{e}"
    );
    let e = load_error(
        "bad_stats",
        &format!("{axis}values = [0.04]\n[table]\nstats = [\"pressure_iteration\"]\n"),
    );
    assert!(
        e.contains("table.stats") && e.contains("no column `pressure_iteration`"),
        "{e}"
    );
    let e = load_error(
        "bad_probe",
        &format!("{axis}values = [0.04]\n[table]\nprobes = [\"fron\"]\n"),
    );
    assert!(
        e.contains("table.probes") && e.contains("no probe `fron`"),
        "{e}"
    );
    let e = load_error(
        "bad_zip",
        "combine = \"zip\"\n[[axis]]\nkey = \"particle_radius\"\nvalues = [0.04, 0.02]\n[[axis]]\nkey = \"end_time\"\nvalues = [1.0]\n",
    );
    assert!(
        e.contains("axis[1].values") && e.contains("equal length"),
        "{e}"
    );
    let e = load_error(
        "bad_name",
        &format!("name = \"../up\"\n{axis}values = [0.04]\n"),
    );
    assert!(
        e.contains("key `name`") && e.contains("names a folder"),
        "{e}"
    );
    let e = load_error(
        "bad_montage",
        &format!("{axis}values = [0.04]\n[montage]\nset = [\"render.rnage=[0,5]\"]\n"),
    );
    assert!(e.contains("montage.set") && e.contains("rnage"), "{e}");
    let e = load_error(
        "repeated",
        "[[axis]]\nkey = \"pressure.max_iterations\"\nlin = { from = 2, to = 3, count = 3 }\n",
    );
    assert!(e.contains("axis[0].values") && e.contains("twice"), "{e}");
    // through the command: nothing is created
    let file = sweep_file("cli_bad_point", &format!("{axis}values = [0.04, -1.0]\n"));
    let out_dir = file.with_file_name("out");
    let out = smelt(&[
        "sweep",
        file.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("point 1"));
    assert!(
        !out_dir.exists(),
        "a refused sweep created {}",
        out_dir.display()
    );
}

/// The table's rows as (header, rows), without the wall-time column.
fn table_without_wall_time(dir: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(dir.join("sweep.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let wall = header.iter().position(|h| h == "wall_s").unwrap();
    let drop = |v: Vec<String>| {
        v.into_iter()
            .enumerate()
            .filter(|(i, _)| *i != wall)
            .map(|(_, s)| s)
            .collect::<Vec<_>>()
    };
    let rows = lines
        .map(|l| drop(l.split(',').map(String::from).collect()))
        .collect();
    (drop(header), rows)
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_dir(&path, &target);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}

const STUDY: &str = "until = 0.1
set = [\"output.interval=0.05\"]

[[axis]]
key = \"particle_radius\"
label = \"R\"
values = [0.04, 0.02]

[[axis]]
key = \"pressure.density_error_percent\"
label = \"tol\"
log = { from = 0.05, to = 0.5, count = 2 }

[table]
stats = [\"pressure_iterations\", \"density_error_avg_percent\"]
";

#[test]
fn a_study_runs_locally_resumes_and_runs_the_same_on_slurm() {
    if common::gpu().is_none() {
        return;
    }
    let file = sweep_file("study", STUDY);
    let base = file.parent().unwrap().to_path_buf();
    let f = file.to_str().unwrap();
    let local = base.join("local");
    ok(&["sweep", f, "--out", local.to_str().unwrap()]);
    let (header, rows) = table_without_wall_time(&local);
    assert_eq!(
        header,
        [
            "point",
            "folder",
            "particle_radius",
            "pressure.density_error_percent",
            "status",
            "steps",
            "time_s",
            "pressure_iterations",
            "density_error_avg_percent",
            "front",
            "height",
            "diagnosis"
        ]
    );
    let folders: Vec<&str> = rows.iter().map(|r| r[1].as_str()).collect();
    assert_eq!(
        folders,
        [
            "000_R=0.04_tol=0.05",
            "001_R=0.04_tol=0.5",
            "002_R=0.02_tol=0.05",
            "003_R=0.02_tol=0.5"
        ]
    );
    for r in &rows {
        assert_eq!(r[4], "completed", "{r:?}");
        let t: f64 = r[6].parse().unwrap();
        assert!((0.1..0.11).contains(&t), "{r:?}");
        // the last row of each run's own files, as written
        let stats = std::fs::read_to_string(local.join(&r[1]).join("stats.csv")).unwrap();
        let last: Vec<&str> = stats.lines().last().unwrap().split(',').collect();
        assert_eq!(last[8], r[7], "pressure_iterations of {}", r[1]);
    }
    // the finer points have more particles: the table tells the runs apart
    assert_ne!(rows[0][9], rows[2][9]);
    let montage = image::open(local.join("montage.png")).unwrap();
    // 2 x 2 tiles of 640 x 360 with labels and gaps
    assert!(
        montage.width() > 2 * 640 && montage.width() < 2 * 700,
        "{}",
        montage.width()
    );
    assert!(montage.height() > 2 * 360, "{}", montage.height());

    // a second call runs nothing
    let modified = |d: &Path| {
        std::fs::metadata(d.join("001_R=0.04_tol=0.5").join("run.json"))
            .unwrap()
            .modified()
            .unwrap()
    };
    let before = modified(&local);
    let log = ok(&["sweep", f, "--out", local.to_str().unwrap()]);
    assert_eq!(log.matches("done before").count(), 4, "{log}");
    assert_eq!(modified(&local), before);

    // the same folders under other settings are not this sweep's runs: gathered, they are
    // stale, and nothing of them goes into the table
    let other = sweep_file(
        "other",
        &STUDY.replace("output.interval=0.05", "output.interval=0.025"),
    );
    let elsewhere = base.join("other");
    ok(&[
        "sweep",
        other.to_str().unwrap(),
        "--slurm",
        "--out",
        elsewhere.to_str().unwrap(),
    ]);
    for p in [
        "000_R=0.04_tol=0.05",
        "001_R=0.04_tol=0.5",
        "002_R=0.02_tol=0.05",
        "003_R=0.02_tol=0.5",
    ] {
        copy_dir(&local.join(p), &elsewhere.join(p));
    }
    ok(&["sweep", "--gather", elsewhere.to_str().unwrap()]);
    let (_, stale) = table_without_wall_time(&elsewhere);
    for r in &stale {
        assert_eq!(r[4], "stale", "{r:?}");
        assert!(r[5].is_empty() && r[7].is_empty(), "{r:?}");
    }

    // an interrupted point: its run stopped at half the time, then the sweep resumes it
    let resumed = base.join("resumed");
    let point1 = resumed.join("001_R=0.04_tol=0.5");
    let scene = common::repo_file("scenes/validation/dam_break_2d.toml");
    ok(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        point1.to_str().unwrap(),
        "--until",
        "0.05",
        "--quiet",
        "--set",
        "output.interval=0.05",
        "--set",
        "particle_radius=0.04",
        "--set",
        "pressure.density_error_percent=0.5",
    ]);
    ok(&["sweep", f, "--out", resumed.to_str().unwrap()]);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(point1.join("run.json")).unwrap()).unwrap();
    assert_eq!(
        json["resumed"], true,
        "point 1 was run again instead of resumed"
    );
    assert_eq!(
        table_without_wall_time(&resumed),
        (header.clone(), rows.clone())
    );

    // the same study as a job array
    if Command::new("sinfo")
        .arg("-h")
        .output()
        .map(|o| !o.status.success())
        .unwrap_or(true)
    {
        assert!(
            std::env::var("SMELT_REQUIRE_SLURM").is_err(),
            "SMELT_REQUIRE_SLURM is set but `sinfo` does not reach a Slurm cluster"
        );
        eprintln!("SKIPPED: the Slurm part: no Slurm cluster here (`sinfo` fails; .ci/slurm-localhost starts one)");
        return;
    }
    let cluster = base.join("slurm");
    let said = String::from_utf8_lossy(
        &Command::new(env!("CARGO_BIN_EXE_smelt"))
            .args(["sweep", f, "--slurm", "--out", cluster.to_str().unwrap()])
            .output()
            .unwrap()
            .stdout,
    )
    .into_owned();
    assert!(said.contains("submit with"), "{said}");
    let submitted = Command::new("sh")
        .arg(cluster.join("submit.sh"))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&submitted.stdout).into_owned();
    assert!(
        submitted.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&submitted.stderr)
    );
    let gather = text
        .split("gather job ")
        .nth(1)
        .and_then(|s| s.split(':').next())
        .unwrap_or_else(|| panic!("no gather job id in {text:?}"))
        .to_string();
    let started = Instant::now();
    loop {
        let q = Command::new("squeue")
            .args(["-h", "-j", &gather])
            .output()
            .unwrap();
        if String::from_utf8_lossy(&q.stdout).trim().is_empty() {
            break;
        }
        assert!(
            started.elapsed() < Duration::from_secs(600),
            "the Slurm jobs did not finish in 10 minutes: {}",
            String::from_utf8_lossy(&q.stdout)
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    assert!(
        cluster.join("sweep.csv").is_file(),
        "no table after the gather job; its log: {}",
        std::fs::read_to_string(cluster.join("slurm").join("gather.out")).unwrap_or_default()
    );
    assert_eq!(table_without_wall_time(&cluster), (header, rows));
    assert!(cluster.join("montage.png").is_file());
}

/// The example in docs/commands.md is a valid sweep of 6 points (its scene path is relative
/// to a sweep file one folder below the repository's root).
#[test]
fn the_manuals_example_sweep_is_valid() {
    let manual = std::fs::read_to_string(common::repo_file("docs/commands.md")).unwrap();
    let example = manual
        .split("```toml\n")
        .nth(1)
        .and_then(|s| s.split("```").next())
        .expect("a toml block in docs/commands.md");
    let root = common::temp_dir("manual_sweep");
    std::os::unix::fs::symlink(common::repo_file("scenes"), root.join("scenes")).unwrap();
    std::fs::create_dir_all(root.join("sweeps")).unwrap();
    let file = root.join("sweeps").join("example.toml");
    std::fs::write(&file, example).unwrap();
    let sweep = Sweep::load(&file).unwrap();
    let labels: Vec<&str> = sweep.points.iter().map(|p| p.label.as_str()).collect();
    assert_eq!(labels[0], "R=0.02 tol=0.05");
    assert_eq!(labels[5], "R=0.005 tol=0.5");
    assert_eq!(sweep.columns(), 2);
}
