//! `wheelflat profile-export`: a wheel or rail profile as `y_mm,z_mm` CSV (the conventions of
//! `contact`: wheel z down from the nominal circle, rail z up from the crown, y outward).

use crate::contact::ProfileKind;
use crate::contact::format::{EXPORT_EVERY, to_csv};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

#[derive(Debug, Clone, Args)]
#[command(group(clap::ArgGroup::new("profile").required(true).args(["wheel", "rail"])))]
pub struct ProfileExportArgs {
    /// Wheel profile: LMA, LMB10, S1002, or a file.
    #[arg(long, value_name = "NAME|FILE")]
    pub wheel: Option<String>,
    /// Rail profile: CHN60, 60E1, or a file.
    #[arg(long, value_name = "NAME|FILE")]
    pub rail: Option<String>,
    /// Output CSV file.
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
}

pub fn run(args: &ProfileExportArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let (spec, kind) = match (&args.wheel, &args.rail) {
        (Some(w), _) => (w, ProfileKind::Wheel),
        (None, Some(r)) => (r, ProfileKind::Rail),
        (None, None) => anyhow::bail!("give --wheel NAME or --rail NAME"),
    };
    let profile = super::contact::load_profile(spec, kind)?;
    let text = to_csv(&profile, EXPORT_EVERY);
    crate::io::atomic::write_atomic(&args.out, |w| w.write_all(text.as_bytes()))?;
    writeln!(
        out,
        "wrote {} ({} profile {}, y_mm,z_mm)",
        args.out.display(),
        match kind {
            ProfileKind::Wheel => "wheel",
            ProfileKind::Rail => "rail",
        },
        profile.name
    )?;
    Ok(())
}
