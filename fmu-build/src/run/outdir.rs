//! The output folder of `fmu-build run`, written as a whole: a run writes every file into a
//! staging folder inside it (`unfinished-run-<pid>/`, where the CSVs grow row by row, so a
//! killed run still leaves every row it measured), and commits at the end: each file moves
//! into place with a rename (atomic on one file system), the files an earlier run of this
//! tool listed in the folder's manifest and this run did not write are removed, and the new
//! manifest is written. A run that recorded nothing commits nothing: the folder stays as it
//! was. Files this tool did not write are never touched.

use std::fs;
use std::path::{Path, PathBuf};

/// The manifest: the files the last run wrote, one relative path a line.
pub const MANIFEST: &str = ".fmu-build-run.manifest";
/// The staging folders' prefix.
const STAGING: &str = "unfinished-run-";

/// A run's outputs while it runs.
pub struct Staging {
    out: PathBuf,
    dir: PathBuf,
}

impl Staging {
    /// Creates `out` (if needed) and a fresh staging folder in it.
    pub fn create(out: &Path) -> Result<Staging, String> {
        fs::create_dir_all(out).map_err(|e| format!("cannot create the output folder {}: {e}", out.display()))?;
        let dir = out.join(format!("{STAGING}{}", std::process::id()));
        if dir.exists() {
            fs::remove_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        Ok(Staging { out: out.to_path_buf(), dir })
    }

    /// Where this run writes (the staging folder).
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Moves every staged file into the output folder, removes what the previous manifest
    /// listed and this run did not write, writes the new manifest and removes the staging
    /// folder. Returns the files written, relative to the output folder.
    pub fn commit(self) -> Result<Vec<String>, String> {
        self.commit_with(false)
    }

    /// As `commit`, but keeping every file the previous manifest listed (a summary rebuilt
    /// over a folder's runs, a sitting continued): the new manifest lists both.
    pub fn commit_keeping(self) -> Result<Vec<String>, String> {
        self.commit_with(true)
    }

    fn commit_with(self, keep: bool) -> Result<Vec<String>, String> {
        let mut files = Vec::new();
        collect(&self.dir, &self.dir, &mut files)?;
        files.sort();
        for f in &files {
            let to = self.out.join(f);
            if let Some(parent) = to.parent() {
                fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
            }
            fs::rename(self.dir.join(f), &to).map_err(|e| format!("{}: {e}", to.display()))?;
        }
        let before = previous(&self.out);
        for old in before.iter().filter(|_| !keep) {
            if !files.contains(old) && is_plain_relative(old) {
                let p = self.out.join(old);
                if p.is_file() {
                    fs::remove_file(&p).map_err(|e| format!("{}: {e}", p.display()))?;
                }
                // The folders it leaves empty (a scenario no longer run).
                let mut dir = p.parent().map(Path::to_path_buf);
                while let Some(d) = dir.filter(|d| d.starts_with(&self.out) && d != &self.out) {
                    if fs::remove_dir(&d).is_err() {
                        break;
                    }
                    dir = d.parent().map(Path::to_path_buf);
                }
            }
        }
        if keep {
            for old in before {
                if !files.contains(&old) && self.out.join(&old).is_file() {
                    files.push(old);
                }
            }
            files.sort();
        }
        let manifest = self.out.join(MANIFEST);
        let tmp = self.out.join(format!("{MANIFEST}.tmp"));
        fs::write(&tmp, files.join("\n") + "\n").map_err(|e| format!("{}: {e}", tmp.display()))?;
        fs::rename(&tmp, &manifest).map_err(|e| format!("{}: {e}", manifest.display()))?;
        fs::remove_dir_all(&self.dir).map_err(|e| format!("{}: {e}", self.dir.display()))?;
        Ok(files)
    }

    /// Takes over an unfinished run's staging folder `dir` (left by a run that was killed or
    /// emergency-stopped): its files become this staging's, to be committed with it.
    pub fn adopt(&self, dir: &Path) -> Result<Vec<String>, String> {
        let mut files = Vec::new();
        collect(dir, dir, &mut files)?;
        for f in &files {
            let to = self.dir.join(f);
            if let Some(parent) = to.parent() {
                fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
            }
            fs::rename(dir.join(f), &to).map_err(|e| format!("{}: {e}", to.display()))?;
        }
        fs::remove_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        Ok(files)
    }

    /// Removes the staging folder and everything in it: the output folder stays as it was.
    pub fn abandon(self) -> Result<(), String> {
        fs::remove_dir_all(&self.dir).map_err(|e| format!("{}: {e}", self.dir.display()))
    }
}

/// The files the previous run listed.
fn previous(out: &Path) -> Vec<String> {
    fs::read_to_string(out.join(MANIFEST))
        .map(|t| t.lines().map(str::trim).filter(|l| !l.is_empty()).map(str::to_string).collect())
        .unwrap_or_default()
}

/// A manifest line that stays inside the folder (no absolute path, no "..").
fn is_plain_relative(p: &str) -> bool {
    let path = Path::new(p);
    !path.is_absolute() && path.components().all(|c| matches!(c, std::path::Component::Normal(_)))
}

fn collect(root: &Path, dir: &Path, out: &mut Vec<String>) -> Result<(), String> {
    for entry in fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))? {
        let entry = entry.map_err(|e| format!("{}: {e}", dir.display()))?;
        let p = entry.path();
        if p.is_dir() {
            collect(root, &p, out)?;
        } else if let Ok(rel) = p.strip_prefix(root) {
            out.push(rel.to_string_lossy().into_owned());
        }
    }
    Ok(())
}

/// Unfinished runs' staging folders left in `out` (a run killed before it committed): their
/// rows are kept there, and a new run says so.
pub fn leftovers(out: &Path) -> Vec<PathBuf> {
    let mine = format!("{STAGING}{}", std::process::id());
    fs::read_dir(out)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| e.path())
                .filter(|p| p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with(STAGING) && n != mine))
                .collect()
        })
        .unwrap_or_default()
}

/// Bytes free for an unprivileged writer on the file system of `path` (its nearest existing
/// ancestor).
pub fn free_bytes(path: &Path) -> Option<u64> {
    let mut p = Some(path);
    while let Some(dir) = p {
        if dir.exists() {
            let s = rustix::fs::statvfs(dir).ok()?;
            return Some(s.f_bavail.saturating_mul(s.f_frsize));
        }
        p = dir.parent();
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    impl Staging {
        fn write(&self, name: &str, text: &str) -> Result<(), String> {
            let p = self.dir.join(name);
            if let Some(parent) = p.parent() {
                fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
            }
            fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))
        }
    }

    #[test]
    fn a_commit_replaces_the_previous_runs_files_and_keeps_the_users() {
        let tmp = tempfile::tempdir().expect("temp dir");
        let out = tmp.path().join("out");
        let first = Staging::create(&out).expect("staging");
        first.write("A/lqi.csv", "1").expect("write");
        first.write("C/lqi.csv", "1").expect("write");
        first.write("metrics.json", "{}").expect("write");
        first.commit().expect("commit");
        fs::write(out.join("notes.txt"), "mine").expect("user file");
        let second = Staging::create(&out).expect("staging");
        second.write("A/lqi.csv", "2").expect("write");
        second.write("metrics.json", "{}").expect("write");
        let files = second.commit().expect("commit");
        assert_eq!(files, vec!["A/lqi.csv", "metrics.json"]);
        assert_eq!(fs::read_to_string(out.join("A/lqi.csv")).expect("read"), "2");
        assert!(!out.join("C").exists(), "the old scenario's file and its folder are gone");
        assert_eq!(fs::read_to_string(out.join("notes.txt")).expect("read"), "mine");
        let third = Staging::create(&out).expect("staging");
        third.write("metrics.json", "{\"x\": 1}").expect("write");
        third.abandon().expect("abandon");
        assert_eq!(fs::read_to_string(out.join("metrics.json")).expect("read"), "{}", "untouched");
        assert!(leftovers(&out).is_empty());
    }

    #[test]
    fn free_space_is_known_for_a_folder_not_yet_made() {
        let tmp = tempfile::tempdir().expect("temp dir");
        assert!(free_bytes(&tmp.path().join("a/b/c")).is_some_and(|b| b > 0));
    }
}
