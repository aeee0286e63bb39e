//! `wheelflat merge`: study files of one study (shards of a job array, partial runs) into the file a
//! single run of the study writes, rows sorted by point index.

use crate::io::study_file::merge;
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

#[derive(Debug, Clone, Args)]
pub struct MergeArgs {
    /// The study files to merge (the same study; shards or partial runs).
    #[arg(value_name = "FILE", required = true)]
    pub files: Vec<PathBuf>,
    /// The merged study file.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
}

pub fn run(args: &MergeArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let table = merge(&args.files, &args.out)?;
    let total = table.definition.grid.len();
    let have = table.rows.len();
    writeln!(
        out,
        "merged        {} files into {}: {have} of {total} points{}",
        args.files.len(),
        args.out.display(),
        if have < total {
            format!(
                " ({} missing: rerun the study on this file to complete it)",
                total - have
            )
        } else {
            String::new()
        }
    )?;
    Ok(())
}
