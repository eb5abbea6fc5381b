//! Output directories written atomically: files go to a temporary sibling, which is renamed
//! into place only when everything is written, so a failed run leaves nothing half-written.

use anyhow::{Context, Result, bail};
use std::fs;
use std::path::{Path, PathBuf};

/// An output directory being written.
pub struct PendingDirectory {
    target: PathBuf,
    staging: PathBuf,
}

impl PendingDirectory {
    /// Starts writing `target`; refuses an existing target unless `force`.
    pub fn create(target: &Path, force: bool) -> Result<Self> {
        if target.exists() && !force {
            bail!("{} already exists (use --force to replace it)", target.display());
        }
        let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
        let staging = target.with_file_name(format!(".{name}.partial-{}", std::process::id()));
        if staging.exists() {
            fs::remove_dir_all(&staging).with_context(|| format!("removing {}", staging.display()))?;
        }
        fs::create_dir_all(&staging).with_context(|| format!("creating {}", staging.display()))?;
        Ok(PendingDirectory { target: target.to_path_buf(), staging })
    }

    /// The (staging) directory to write files into.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// Moves the finished directory into place, replacing an old one.
    pub fn commit(self) -> Result<PathBuf> {
        if self.target.exists() {
            fs::remove_dir_all(&self.target).with_context(|| format!("removing {}", self.target.display()))?;
        }
        fs::rename(&self.staging, &self.target)
            .with_context(|| format!("moving {} to {}", self.staging.display(), self.target.display()))?;
        Ok(self.target.clone())
    }
}

impl Drop for PendingDirectory {
    fn drop(&mut self) {
        // Only reached with the staging directory still present when commit did not happen.
        let _ = fs::remove_dir_all(&self.staging);
    }
}
