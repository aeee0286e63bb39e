//! Reading sets of roughness files into sections for the reconstruction. One bad file is reported and
//! skipped; the others still load.

use crate::files::{cap, read_capped};
use crate::reconstruction::format::{ColumnOptions, parse_auto};
use crate::reconstruction::pipeline::SectionInput;
use std::path::Path;

/// The sections in `paths` (a three-column file may hold several) and a warning per problem, each
/// naming its file (and line, where the parser knows it).
pub fn load_sections(paths: &[impl AsRef<Path>], columns: &ColumnOptions) -> (Vec<SectionInput>, Vec<String>) {
    let (sections, warnings) = load_section_files(paths, columns);
    (sections.into_iter().map(|(_, s)| s).collect(), warnings)
}

/// As [`load_sections`], each section with the index in `paths` of the file it came from, so that
/// settings given per file still find their file when an earlier one was skipped.
pub fn load_section_files(
    paths: &[impl AsRef<Path>],
    columns: &ColumnOptions,
) -> (Vec<(usize, SectionInput)>, Vec<String>) {
    let mut sections = Vec::new();
    let mut warnings = Vec::new();
    for (file, path) in paths.iter().enumerate() {
        let path = path.as_ref();
        let name = path.display().to_string();
        // Through the cap: a device such as /dev/zero reports size 0 and never ends.
        let bytes = match read_capped(path, cap::ROUGHNESS) {
            Ok(b) => b,
            Err(e) => {
                warnings.push(format!("{e}; skipped"));
                continue;
            }
        };
        match parse_auto(&bytes, &name, columns) {
            Ok(traces) => {
                for trace in traces {
                    // The parser words its warnings like its errors: "file, line n: …".
                    warnings.extend(trace.warnings.iter().cloned());
                    sections.push((
                        file,
                        SectionInput {
                            source: trace.source.clone(),
                            positions: trace.positions,
                            deviations: trace.deviations,
                            lateral: trace.lateral,
                            reversed: None,
                            window: None,
                        },
                    ));
                }
            }
            Err(e) => warnings.push(format!("{e}; skipped")),
        }
    }
    (sections, warnings)
}
