//! Result directories written atomically: everything goes into a hidden staging directory
//! beside the target, renamed into place only when complete, so an interrupted run never
//! leaves a directory that looks like a finished result.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};

/// A staging directory that becomes `target` on [`StagedDir::commit`] and is removed if dropped.
pub struct StagedDir {
    target: PathBuf,
    staging: PathBuf,
    force: bool,
    done: bool,
}

impl StagedDir {
    /// Refuses an existing `target` unless `force`; creates the staging directory.
    pub fn create(target: &Path, force: bool) -> anyhow::Result<StagedDir> {
        if target.exists() && !force {
            bail!(
                "{} already exists: pass --force to replace it, or --out to choose another directory",
                target.display()
            );
        }
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent)
            .with_context(|| format!("cannot create {}", parent.display()))?;
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "result".into());
        let staging = parent.join(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            std::fs::remove_dir_all(&staging)
                .with_context(|| format!("cannot clear {}", staging.display()))?;
        }
        std::fs::create_dir(&staging)
            .with_context(|| format!("cannot create {}", staging.display()))?;
        Ok(StagedDir {
            target: target.to_path_buf(),
            staging,
            force,
            done: false,
        })
    }

    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Moves the staging directory into place; returns the final path.
    pub fn commit(mut self) -> anyhow::Result<PathBuf> {
        if self.target.exists() {
            if !self.force {
                bail!(
                    "{} appeared while running: not replaced (use --force)",
                    self.target.display()
                );
            }
            std::fs::remove_dir_all(&self.target)
                .with_context(|| format!("cannot remove {}", self.target.display()))?;
        }
        std::fs::rename(&self.staging, &self.target).with_context(|| {
            format!(
                "cannot move {} to {}",
                self.staging.display(),
                self.target.display()
            )
        })?;
        self.done = true;
        Ok(self.target.clone())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}
