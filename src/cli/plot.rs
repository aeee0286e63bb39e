//! `wheelflat plot`: a study file as a figure (PNG, SVG or the figure's CSV), without the explorer:
//! curves for a 1-D study, a heatmap for a 2-D one, or its cuts as curves.

use crate::io::figure::FigureFormat;
use crate::io::study_figure::{Layout, study_figure};
use crate::io::study_file::StudyTable;
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

#[derive(Debug, Clone, Args)]
pub struct PlotArgs {
    /// A study file (`wheelflat study --out`).
    #[arg(value_name = "STUDY")]
    pub study: PathBuf,
    /// The figure: .png, .svg or .csv.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// The column to show: any output column of the study file (p1_kn … dt_s).
    #[arg(long, value_name = "COLUMN", default_value = "p1_kn")]
    pub value: String,
    /// For a 2-D study: curves along the named varied parameter (one per value of the other), the
    /// cuts of the map, instead of the heatmap.
    #[arg(long, value_name = "NAME")]
    pub curves_along: Option<String>,
}

pub fn run(args: &PlotArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    anyhow::ensure!(
        FigureFormat::from_path(&args.out).is_some(),
        "--out {}: use .png, .svg or .csv",
        args.out.display()
    );
    let table = StudyTable::read(&args.study)?;
    let axes = &table.definition.grid.axes;
    let layout = match &args.curves_along {
        None => Layout::Auto,
        Some(name) => {
            let along = axes
                .iter()
                .position(|a| a.variable.name() == name || a.variable.column() == name);
            let along = along.ok_or_else(|| {
                let names: Vec<&str> = axes.iter().map(|a| a.variable.name()).collect();
                anyhow::anyhow!(
                    "--curves-along {}: the study varies {}",
                    crate::files::quote(name),
                    names.join(" and ")
                )
            })?;
            Layout::Curves { along }
        }
    };
    let figure = study_figure(&table, &args.value, layout).map_err(|e| anyhow::anyhow!("--value: {e}"))?;
    figure.export(&args.out)?;
    writeln!(
        out,
        "plotted       {} of {} points of {} to {}",
        table.rows.len(),
        table.definition.grid.len(),
        args.study.display(),
        args.out.display()
    )?;
    Ok(())
}
