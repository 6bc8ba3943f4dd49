//! `fmu-build report DIR`: a run's folder summarised again from its files alone (`sitting`):
//! the CSVs and the records beside them give metrics.json, report.md and the plots, with the
//! code the run itself writes them with. An unfinished run's staging folder (left by a kill or
//! an emergency stop) is taken into the folder first, its runs marked as the process left
//! them, so nothing measured is left out of the summary.

use std::path::Path;

use super::config::RunConfig;
use super::outdir::{self, Staging};
use super::summary::{self, Exit};
use super::{console, sitting};

/// Rebuilds the summary of the run folder `dir`.
pub fn report_command(dir: &Path) -> Result<Exit, String> {
    if !dir.is_dir() {
        return Err(format!("{} is not a folder of `fmu-build run`'s outputs", dir.display()));
    }
    let staging = Staging::create(dir)?;
    for left in outdir::leftovers(dir) {
        let files = staging.adopt(&left)?;
        console::err(&format!(
            "fmu-build: took in {} file(s) of the unfinished run in {} (killed or emergency-stopped)",
            files.len(),
            left.display()
        ));
    }
    // The adopted files first, so that their records are read with the folder's.
    staging.commit_keeping()?;
    summarise(dir)
}

/// Writes the summary of the folder `dir` from its files and prints it.
pub fn summarise(dir: &Path) -> Result<Exit, String> {
    if !dir.join(sitting::SUITE).exists() {
        return Err(format!(
            "{} has no {} (the record `fmu-build run` writes beside its CSVs): not a run's folder, or one written \
             by an older version",
            dir.display(),
            sitting::SUITE
        ));
    }
    let loaded = sitting::load(dir)?;
    if loaded.results.is_empty() {
        return Err(format!("{}: no run recorded a row", dir.display()));
    }
    let config = RunConfig::new(&loaded.opts, &loaded.results, loaded.fmus.clone());
    let staging = Staging::create(dir)?;
    if let Err(e) = summary::write(staging.dir(), dir, &loaded.results, &config, &loaded.opts.scenarios, &loaded.ending)
    {
        staging.abandon()?;
        return Err(e);
    }
    staging.commit_keeping()?;
    summary::print(&loaded.results, &config, &loaded.opts.scenarios, loaded.opts.source());
    console::out(&format!("\nrebuilt from {} run(s)' CSVs and records -> {}", loaded.results.len(), dir.display()));
    summary::exit(&loaded.results, &loaded.ending, dir)
}
