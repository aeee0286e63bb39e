//! `wheelflat mesh`: STL or OBJ of the flat and the surrounding tread.

use super::{FlatArgs, ShapeArgs};
use crate::geometry::FlatSurface;
use crate::geometry::mesh::{MAX_VERTICES_PER_SIDE, MeshOptions, flat_mesh};
use crate::io::mesh_export::write_obj;
use crate::io::{MeshFormat, export_mesh};
use clap::Args;
use std::io::Write;
use std::path::PathBuf;

#[derive(Debug, Clone, Args)]
pub struct MeshArgs {
    #[command(flatten)]
    pub flat: FlatArgs,
    #[command(flatten)]
    pub shape: ShapeArgs,
    /// Output file; .stl (binary) or .obj, in mm.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Vertices along the rolling direction.
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub nx: usize,
    /// Vertices across the tread.
    #[arg(long, value_name = "N", default_value_t = 200)]
    pub ny: usize,
    /// Tread shown around the flat, as a fraction of its half-length and half-width.
    #[arg(long, value_name = "F", default_value_t = 0.25)]
    pub margin: f64,
    /// Factor on the depth below the tread (1 = true geometry).
    #[arg(long, value_name = "K", default_value_t = 1.0)]
    pub exaggeration: f64,
}

pub fn run(args: &MeshArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    anyhow::ensure!(
        crate::io::MeshFormat::from_path(&args.out).is_some(),
        "cannot tell the mesh format of {}: use a .stl or .obj file name",
        args.out.display()
    );
    let surface = super::surface(&args.flat, &args.shape)?;
    let options = MeshOptions {
        nx: args.nx,
        ny: args.ny,
        margin: args.margin,
        depth_exaggeration: args.exaggeration,
    };
    let max = MAX_VERTICES_PER_SIDE;
    if ![args.nx, args.ny].iter().all(|n| (2..=max).contains(n)) {
        let format = crate::io::MeshFormat::from_path(&args.out).unwrap_or(crate::io::MeshFormat::Stl);
        let size = file_size(&surface, &options, format, max)?;
        anyhow::bail!(
            "mesh resolution {} × {} is outside 2 … {max} vertices per side ({max} × {max} already makes {size})",
            args.nx,
            args.ny
        );
    }
    let mesh = flat_mesh(&surface, &options)?;
    let format = export_mesh(&mesh, &args.out)?;
    writeln!(
        out,
        "wrote {} ({:?}, mm): {} vertices, {} triangles",
        args.out.display(),
        format,
        mesh.positions.len(),
        mesh.triangle_count()
    )?;
    Ok(())
}

/// The size of the file of an `n` × `n` mesh in `format`, in words: exact for binary STL (84 bytes and
/// 50 per triangle); for OBJ the vertex and normal lines as long as those of a small mesh of the same
/// flat, the face lines from the digits of their indices.
fn file_size(surface: &FlatSurface, options: &MeshOptions, format: MeshFormat, n: usize) -> anyhow::Result<String> {
    let triangles = 2 * (n - 1) * (n - 1);
    let mb = |bytes: f64| bytes / 1e6;
    Ok(match format {
        MeshFormat::Stl => format!("a binary STL of {:.0} MB", mb(84.0 + 50.0 * triangles as f64)),
        MeshFormat::Obj => {
            let small = flat_mesh(
                surface,
                &MeshOptions {
                    nx: 16,
                    ny: 16,
                    ..*options
                },
            )?;
            let mut text = Vec::new();
            write_obj(&small, &mut text)?;
            let per_vertex = text
                .split(|&b| b == b'\n')
                .filter(|l| l.starts_with(b"v "))
                .map(|l| l.len() + 1)
                .sum::<usize>()
                + text
                    .split(|&b| b == b'\n')
                    .filter(|l| l.starts_with(b"vn "))
                    .map(|l| l.len() + 1)
                    .sum::<usize>();
            let per_vertex = per_vertex as f64 / small.positions.len() as f64;
            let vertices = n * n;
            // Each index is written twice (`a//a`) in a face line, and each vertex is in 3T/V faces.
            let digits: u64 = (1..=vertices as u64).map(|i| u64::from(i.ilog10()) + 1).sum();
            let index_bytes = digits as f64 * (3.0 * triangles as f64 / vertices as f64);
            // "f " + three "a//a" (2 slashes each) + two spaces + newline.
            let faces = triangles as f64 * (2.0 + 3.0 * 2.0 + 2.0 + 1.0) + 2.0 * index_bytes;
            format!("an OBJ of ~{:.0} MB", mb(per_vertex * vertices as f64 + faces))
        }
    })
}
