//! The whole explorer rendered through wgpu on a software adapter: the 3D view must show the mesh, and
//! its PNG export must hold the same pixels.
//!
//! Needs a wgpu adapter: Mesa's llvmpipe through GL, or lavapipe after
//! `apt-get install -y mesa-vulkan-drivers libvulkan1` (what `.ci/run` installs).

mod support;

use egui_kittest::kittest::Queryable;
use support::explorer::{explorer, wait_for_jobs};

type Rgba = [u8; 4];

fn distance(a: Rgba, b: Rgba) -> i32 {
    (0..3).map(|i| (a[i] as i32 - b[i] as i32).abs()).sum()
}

/// Mean colour of a square patch of `size` pixels centred at (x, y).
fn patch(pixel: &dyn Fn(u32, u32) -> Rgba, x: u32, y: u32, size: u32) -> Rgba {
    let mut sum = [0u32; 4];
    for dy in 0..size {
        for dx in 0..size {
            let p = pixel(x + dx - size / 2, y + dy - size / 2);
            for i in 0..4 {
                sum[i] += p[i] as u32;
            }
        }
    }
    sum.map(|s| (s / (size * size)) as u8)
}

/// The flat's deep centre is coloured far from the tread around it and from the view's background.
fn assert_shows_the_flat(pixel: &dyn Fn(u32, u32) -> Rgba, width: u32, height: u32) {
    // The colour bar sits at the right: look at the left 70 %.
    let (cx, cy) = ((width as f32 * 0.35) as u32 + width / 8, height / 2);
    let centre = patch(pixel, cx, cy, 9);
    let corner = patch(pixel, 8, 8, 9);
    assert!(
        distance(centre, corner) > 100,
        "centre {centre:?} vs background {corner:?}"
    );
    let differing = (0..height)
        .step_by(4)
        .flat_map(|y| (0..width * 7 / 10).step_by(4).map(move |x| (x, y)))
        .filter(|&(x, y)| distance(pixel(x, y), corner) > 30)
        .count();
    let total = (height / 4 * (width * 7 / 10 / 4)) as usize;
    assert!(
        differing * 5 > total,
        "only {differing} of {total} samples show the mesh"
    );
}

#[test]
fn the_3d_view_draws_the_mesh_and_exports_it() {
    let mut h = explorer(true);
    let image = h.render().expect("render");
    let rect = h.state().view_rect().expect("the Flat tab shows the 3D view");
    let ppp = image.width() as f32 / 1400.0;
    let (x0, y0) = ((rect.min.x * ppp) as u32, (rect.min.y * ppp) as u32);
    let (w, hgt) = ((rect.width() * ppp) as u32, (rect.height() * ppp) as u32);
    let pixel = |x: u32, y: u32| image.get_pixel(x0 + x, y0 + y).0;
    assert_shows_the_flat(&pixel, w, hgt);

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("view.png");
    h.get_by_label("Exports").click();
    h.run();
    h.get_by_label("Export file")
        .set_text_value_accesskit(path.to_str().unwrap());
    h.run();
    h.get_by_label("3D view").click();
    wait_for_jobs(&mut h);
    let notice = h.state().session.notice.clone();
    assert!(path.exists(), "{notice:?}");
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let rect = h.state().view_rect().unwrap();
    assert!(
        (info.width as f32 - rect.width() * ppp).abs() <= 2.0,
        "{} vs {}",
        info.width,
        rect.width()
    );
    let width = info.width;
    let exported = |x: u32, y: u32| {
        let i = ((y * width + x) * 4) as usize;
        [buf[i], buf[i + 1], buf[i + 2], buf[i + 3]]
    };
    assert_shows_the_flat(&exported, info.width, info.height);
}
