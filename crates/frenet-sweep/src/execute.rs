//! Running a plan into a sweep directory: the directory's identity (the plan and the base
//! scenario it was started with), the runs of one shard in parallel with rayon, each finished
//! run appended to the journal, and the results tables written from the journals.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

use rayon::prelude::*;

use crate::journal::{Journal, JournalError, read_each};
use crate::plan::Plan;
use crate::row::{Cell, Row, metric_cells, param_cell};
use crate::shard::Shard;
use crate::table::{Table, TableBuilder, TableError};

/// The base scenario of a plan, read once.
#[derive(Clone, Debug)]
pub struct Base {
    pub text: String,
    /// The file as shown in messages.
    pub file: String,
    pub stem: String,
    /// Resolves the scenario's relative paths (its URDF, its path file).
    pub dir: Option<PathBuf>,
}

impl Base {
    /// The plan's base scenario: its file, or the built-in paper case.
    pub fn of(plan: &Plan) -> Result<Base, SweepError> {
        match &plan.scenario {
            Some(f) => {
                let text = std::fs::read_to_string(f).map_err(|e| SweepError::Io {
                    file: f.display().to_string(),
                    message: format!("cannot read the plan's scenario: {e}"),
                })?;
                Ok(Base {
                    text,
                    file: f.display().to_string(),
                    stem: f
                        .file_stem()
                        .map(|s| s.to_string_lossy().into_owned())
                        .unwrap_or_else(|| "scenario".into()),
                    dir: f.parent().map(Path::to_path_buf),
                })
            }
            None => Ok(Base {
                text: frenet_sim::scenario::PAPER_HELIX_TOML.to_string(),
                file: "<built-in paper case>".into(),
                stem: "paper-helix".into(),
                dir: None,
            }),
        }
    }

    /// The scenario of run `i` of `plan`.
    pub fn scenario(&self, plan: &Plan, i: u64) -> Result<frenet_sim::Scenario, SweepError> {
        frenet_sim::Scenario::from_toml_with(
            &self.text,
            &self.file,
            &self.stem,
            self.dir.as_deref(),
            &plan.overrides(i),
        )
        .map_err(|error| SweepError::Scenario { run: i, error })
    }
}

#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error("run {run}: {error}")]
    Scenario {
        run: u64,
        error: frenet_sim::ScenarioError,
    },
    #[error(transparent)]
    Journal(#[from] JournalError),
    #[error(transparent)]
    Table(#[from] TableError),
    #[error("{file}: {message}")]
    Io { file: String, message: String },
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> SweepError + '_ {
    move |e| SweepError::Io {
        file: path.display().to_string(),
        message: e.to_string(),
    }
}

/// Which runs keep their time series (`runs/run-NNNNNN/`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Keep {
    None,
    /// Only runs that ended early.
    Failed,
    All,
}

/// Files a sweep directory may hold that are the sweep's own: `--force` removes these and
/// nothing else.
const OWN_FILES: [&str; 4] = [
    "plan.toml",
    "scenario.toml",
    "results.csv",
    "results.parquet",
];

/// Makes `dir` the directory of this plan: creates it and records the plan and the base
/// scenario on first use; refuses a directory started with another plan or scenario unless
/// `force`, which then removes the sweep's own files (journals, tables, kept runs) and
/// nothing else. Several shards may call this at once on a shared directory.
pub fn prepare_dir(
    dir: &Path,
    plan_text: &str,
    base: &Base,
    force: bool,
) -> Result<(), SweepError> {
    std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    let recorded = |name: &str| std::fs::read_to_string(dir.join(name)).ok();
    let (plan_was, scenario_was) = (recorded("plan.toml"), recorded("scenario.toml"));
    let differs = plan_was.as_deref().is_some_and(|p| p != plan_text)
        || scenario_was.as_deref().is_some_and(|s| s != base.text);
    if differs {
        if !force {
            let what = if plan_was.as_deref() != Some(plan_text) {
                "plan"
            } else {
                "base scenario"
            };
            return Err(SweepError::Io {
                file: dir.display().to_string(),
                message: format!(
                    "this sweep directory was started with another {what} (see its plan.toml and scenario.toml); rerun with --force to discard its results, or choose another --out"
                ),
            });
        }
        remove_own_files(dir)?;
    }
    write_atomically(&dir.join("plan.toml"), plan_text)?;
    write_atomically(&dir.join("scenario.toml"), &base.text)?;
    Ok(())
}

/// Removes the journals, tables, records, figures and kept runs of a sweep directory.
fn remove_own_files(dir: &Path) -> Result<(), SweepError> {
    for entry in std::fs::read_dir(dir).map_err(io_err(dir))? {
        let entry = entry.map_err(io_err(dir))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let journal = name.starts_with("journal") && name.ends_with(".jsonl");
        if journal || OWN_FILES.contains(&name.as_str()) {
            std::fs::remove_file(entry.path()).map_err(io_err(&entry.path()))?;
        }
    }
    let figures = dir.join("figures");
    if figures.is_dir() {
        for entry in std::fs::read_dir(&figures).map_err(io_err(&figures))? {
            let p = entry.map_err(io_err(&figures))?.path();
            if p.extension().is_some_and(|e| e == "png" || e == "svg") {
                std::fs::remove_file(&p).map_err(io_err(&p))?;
            }
        }
        let _ = std::fs::remove_dir(&figures);
    }
    let runs = dir.join("runs");
    if runs.is_dir() {
        for entry in std::fs::read_dir(&runs).map_err(io_err(&runs))? {
            let entry = entry.map_err(io_err(&runs))?;
            let name = entry.file_name().to_string_lossy().into_owned();
            if is_run_dir_name(&name) {
                for f in ["timeseries.csv", "timeseries.parquet", "summary.json"] {
                    let p = entry.path().join(f);
                    if p.exists() {
                        std::fs::remove_file(&p).map_err(io_err(&p))?;
                    }
                }
                // Only if now empty: anything else in it is not ours.
                let _ = std::fs::remove_dir(entry.path());
            }
        }
        let _ = std::fs::remove_dir(&runs);
    }
    Ok(())
}

fn is_run_dir_name(name: &str) -> bool {
    name.strip_prefix("run-")
        .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
}

fn write_atomically(path: &Path, text: &str) -> Result<(), SweepError> {
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    std::fs::write(&tmp, text).map_err(io_err(&tmp))?;
    std::fs::rename(&tmp, path).map_err(io_err(path))
}

/// The name of this machine, for the `host` column.
pub fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .ok()
        .filter(|s| !s.is_empty())
        .or_else(|| std::env::var("HOSTNAME").ok())
        .unwrap_or_else(|| "unknown".into())
}

/// How to run.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    pub jobs: usize,
    pub shard: Shard,
    pub keep: Keep,
}

/// What a call did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    /// Runs of this shard in the plan.
    pub shard_runs: u64,
    /// Already in the journal when the call began (skipped).
    pub skipped: u64,
    /// Run by this call.
    pub ran: u64,
    /// Of those, how many ended early (a termination other than `completed`).
    pub ended_early: u64,
    /// Whether `stop` was raised before every run was done.
    pub stopped: bool,
    /// Wall time of the call's runs [s].
    pub wall_time: f64,
}

/// Runs the shard's runs of `plan` that `dir`'s journal does not hold yet, `jobs` at a time.
/// `progress(done, total)` is called after every run (done counts the skipped ones);
/// raising `stop` lets the runs in flight finish and starts no new one. The first run whose
/// scenario does not validate stops the sweep with its error (the runs finished before it
/// stay in the journal).
pub fn execute(
    plan: &Plan,
    base: &Base,
    dir: &Path,
    opts: Options,
    stop: &AtomicBool,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<Outcome, SweepError> {
    let (journal, done) = Journal::open(&dir.join(opts.shard.journal_name()))?;
    let shard_runs: Vec<u64> = (0..plan.runs()).filter(|&i| opts.shard.has(i)).collect();
    let pending: Vec<u64> = shard_runs
        .iter()
        .copied()
        .filter(|i| !done.contains(i))
        .collect();
    let skipped = (shard_runs.len() - pending.len()) as u64;
    let total = shard_runs.len() as u64;
    // A plan that does not validate fails here, before anything runs.
    if let Some(&first) = pending.first() {
        base.scenario(plan, first)?;
    }
    let host = host_name();
    let counter = AtomicU64::new(skipped);
    let early = AtomicU64::new(0);
    let ran = AtomicU64::new(0);
    let failed = AtomicBool::new(false);
    progress(skipped, total);
    let start = Instant::now();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.jobs.max(1))
        .build()
        .map_err(|e| SweepError::Io {
            file: dir.display().to_string(),
            message: format!("cannot start {} worker threads: {e}", opts.jobs),
        })?;
    let result: Result<(), SweepError> = pool.install(|| {
        pending
            .par_iter()
            .with_max_len(1)
            .try_for_each(|&i| -> Result<(), SweepError> {
                if stop.load(Ordering::Relaxed) || failed.load(Ordering::Relaxed) {
                    return Ok(());
                }
                let outcome = run_one(plan, base, dir, i, opts.keep, &host);
                let row = match outcome {
                    Ok(r) => r,
                    Err(e) => {
                        failed.store(true, Ordering::Relaxed);
                        return Err(e);
                    }
                };
                if !matches!(row.cells.iter().find(|(n, _)| n == "termination"),
                    Some((_, Cell::Text(t))) if t == "completed")
                {
                    early.fetch_add(1, Ordering::Relaxed);
                }
                journal.append(&row)?;
                ran.fetch_add(1, Ordering::Relaxed);
                progress(counter.fetch_add(1, Ordering::Relaxed) + 1, total);
                Ok(())
            })
    });
    result?;
    let ran = ran.load(Ordering::Relaxed);
    Ok(Outcome {
        shard_runs: total,
        skipped,
        ran,
        ended_early: early.load(Ordering::Relaxed),
        stopped: skipped + ran < total,
        wall_time: start.elapsed().as_secs_f64(),
    })
}

/// One run: its scenario, the simulation, the row, and the kept time series if asked.
fn run_one(
    plan: &Plan,
    base: &Base,
    dir: &Path,
    i: u64,
    keep: Keep,
    host: &str,
) -> Result<Row, SweepError> {
    let scenario = base.scenario(plan, i)?;
    let record = keep != Keep::None;
    let result = frenet_sim::simulate(&scenario, record, &mut |_| {});
    let completed = result.termination.is_completed();
    let mut cells: Vec<(String, Cell)> = plan
        .axes
        .iter()
        .zip(plan.values(i))
        .map(|(a, v)| (a.field.clone(), param_cell(&v)))
        .collect();
    cells.extend(metric_cells(&result));
    cells.push(("host".into(), Cell::Text(host.to_string())));
    if keep == Keep::All || (keep == Keep::Failed && !completed) {
        let run_dir = dir.join("runs").join(format!("run-{i:06}"));
        std::fs::create_dir_all(&run_dir).map_err(io_err(&run_dir))?;
        frenet_sim::output::write_timeseries(&run_dir, &result.recorder, scenario.output_format())
            .map_err(|e| SweepError::Io {
                file: e.file,
                message: e.message,
            })?;
        let json = run_dir.join("summary.json");
        let summary = frenet_sim::output::Summary::new(&scenario, &result);
        let text = serde_json::to_string_pretty(&summary).expect("summaries serialize");
        std::fs::write(&json, text).map_err(io_err(&json))?;
    }
    Ok(Row { run: i, cells })
}

/// The journals in `dir` (every shard's).
pub fn journals(dir: &Path) -> Result<Vec<PathBuf>, SweepError> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io_err(dir))? {
        let entry = entry.map_err(io_err(dir))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with("journal") && name.ends_with(".jsonl") {
            out.push(entry.path());
        }
    }
    out.sort();
    Ok(out)
}

/// The table of the rows of `journals` (a run found twice is taken once), read one row at a
/// time.
pub fn read_table(journals: &[PathBuf]) -> Result<Table, SweepError> {
    let mut b = TableBuilder::default();
    for j in journals {
        read_each(j, |r| b.add(r))?;
    }
    Ok(b.finish())
}

/// Writes `results.csv` and `results.parquet` into `out` from the rows of `journals`
/// (a run found twice is taken once). Returns the table.
pub fn write_tables(journals: &[PathBuf], out: &Path) -> Result<Table, SweepError> {
    let table = read_table(journals)?;
    for (name, parquet) in [("results.csv", false), ("results.parquet", true)] {
        let path = out.join(name);
        let tmp = out.join(format!(".{name}.tmp-{}", std::process::id()));
        if parquet {
            table.write_parquet(&tmp)?;
        } else {
            table.write_csv(&tmp)?;
        }
        std::fs::rename(&tmp, &path).map_err(io_err(&path))?;
    }
    Ok(table)
}
