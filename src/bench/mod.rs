//! `vantage bench`: many explorations — suite × strategies × seeds — run in parallel, one JSON
//! line per run, and the per-strategy statistics that compare them.
//!
//! A bench directory holds:
//! - `results.jsonl`: one [`BenchRecord`] per finished run, appended as runs finish (a rerun
//!   with the same directory skips the runs already there, so an interrupted bench resumes);
//! - `summary.md`: per strategy, the median and quartiles of the distance driven until 90, 95
//!   and 99 % of the area was seen, of the moves, decision times, collisions and failures;
//! - `coverage.png`: each strategy's median area-seen curve against distance.
//!
//! `--shard I/N` keeps every N-th run of the (deterministic) run list, starting at the I-th,
//! so N machines can share a bench; [`merge`] joins their directories.
//!
//! Modules, in the order a bench goes: [`suite`] (which scenes), [`run_list`] (which runs, and a
//! shard's share), [`scene_cache`] and [`one_run`] (each run), [`record`] (`results.jsonl`),
//! [`batch`] (all runs in parallel, resume, merge), [`report`] (`summary.md`, `coverage.png`),
//! [`html`] (`report.html`) and [`replays`] (`runs/NAME/`).

pub mod batch;
pub mod html;
pub mod one_run;
pub mod record;
pub mod replays;
pub mod report;
pub mod run_list;
pub mod scene_cache;
pub mod suite;

pub use batch::{BenchSpec, merge, run_bench};
pub use one_run::{Budgets, run_one, run_one_cached, run_one_replayed};
pub use record::BenchRecord;
pub use run_list::{RunKey, Shard, run_list};
pub use suite::{Suite, resolve_suite, suite_scenes};
