//! A sweep as a Slurm job array: `DIR/slurm/array.sbatch` (one task per point, the point
//! chosen by SLURM_ARRAY_TASK_ID, each running `vibrobed sweep --point K`), `gather.sbatch`
//! (`vibrobed collect DIR`, after every task has ended, whatever its outcome) and `submit.sh`,
//! which submits both (`submit.sh --wait` waits for the gather job).

use super::run::write_atomically;
use std::fs;
use std::path::{Path, PathBuf};

/// Absolute paths the batch scripts name: the program, the sweep file and the sweep directory.
#[derive(Debug, Clone)]
pub struct Paths {
    /// The vibrobed binary.
    pub exe: PathBuf,
    /// The sweep file.
    pub sweep: PathBuf,
    /// The sweep directory.
    pub dir: PathBuf,
}

/// `text` quoted for a POSIX shell.
fn quoted(text: &Path) -> String {
    format!("'{}'", text.display().to_string().replace('\'', r"'\''"))
}

/// Writes the scripts for `points` points of the sweep `name` into `DIR/slurm/` and returns
/// that folder. `limits` are passed on to every point's run.
pub fn write_scripts(paths: &Paths, name: &str, points: usize, limits: &[String]) -> Result<PathBuf, String> {
    let folder = paths.dir.join("slurm");
    fs::create_dir_all(&folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let (exe, sweep, dir) = (quoted(&paths.exe), quoted(&paths.sweep), quoted(&paths.dir));
    let logs = paths.dir.join("logs");
    let limits = limits.iter().map(|l| format!(" {l}")).collect::<String>();
    let array = format!(
        "#!/bin/bash\n\
         # One task per point of the sweep `{name}`, written by `vibrobed sweep --slurm`.\n\
         #SBATCH --job-name=vibrobed-{name}\n\
         #SBATCH --array=0-{last}\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --cpus-per-task=1\n\
         #SBATCH --output={logs}/slurm-%A_%a.out\n\
         set -eu\n\
         exec {exe} sweep {sweep} --out {dir} --point \"$SLURM_ARRAY_TASK_ID\"{limits}\n",
        last = points - 1,
        logs = logs.display(),
    );
    let gather = format!(
        "#!/bin/bash\n\
         # Collects the sweep `{name}` once every task of its array has ended.\n\
         #SBATCH --job-name=vibrobed-{name}-gather\n\
         #SBATCH --ntasks=1\n\
         #SBATCH --output={logs}/slurm-gather-%j.out\n\
         set -eu\n\
         exec {exe} collect {dir}\n",
        logs = logs.display(),
    );
    let submit = "#!/bin/sh\n\
         # Submits the array and the gather job that depends on it; `--wait` waits for the gather.\n\
         set -eu\n\
         cd \"$(dirname \"$0\")\"\n\
         array=$(sbatch --parsable array.sbatch)\n\
         echo \"array job ${array%%;*}\"\n\
         sbatch --parsable --dependency=afterany:\"${array%%;*}\" \"$@\" gather.sbatch\n";
    for (file, text) in [("array.sbatch", array.as_str()), ("gather.sbatch", gather.as_str()), ("submit.sh", submit)] {
        let path = folder.join(file);
        write_atomically(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        make_executable(&path)?;
    }
    Ok(folder)
}

fn make_executable(path: &Path) -> Result<(), String> {
    use std::os::unix::fs::PermissionsExt;
    fs::set_permissions(path, fs::Permissions::from_mode(0o755)).map_err(|e| format!("{}: {e}", path.display()))
}
