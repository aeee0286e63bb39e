//! GPU side of the 3D view: pipelines shared by every view, each view's buffers and offscreen targets,
//! and the egui_wgpu paint callback that renders into them.
//!
//! egui's render pass has no depth buffer, so [`ViewCallback::prepare`] renders the mesh into the view's
//! own colour + depth textures and [`ViewCallback::paint`] copies the finished image into egui's pass.

mod mesh_buffers;

use std::collections::HashMap;
use std::sync::Arc;

use eframe::egui;
use eframe::egui_wgpu::{self, wgpu};
use egui::epaint::ViewportInPixels;

use crate::geometry::mesh::Mesh;
use mesh_buffers::{GpuVertex, MeshBuffers};

/// Stops in the depth colour map (uniform array length; must match `COLORMAP_LEN` in view3d.wgsl).
pub const COLORMAP_LEN: usize = 11;

const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Gamma-encoded, like egui's own textures, so the image looks the same whatever the window's format.
const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The `Scene` uniform of view3d.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct SceneUniforms {
    /// Mesh metres to clip space, column-major.
    pub clip_from_mesh: [[f32; 4]; 4],
    /// xyz: unit vector towards the light in the mesh frame.
    pub light_dir: [f32; 4],
    /// x: 1 / deepest depth (0 when there is no flat), y: share of ambient light.
    pub shading: [f32; 4],
    pub wire_color: [f32; 4],
    /// Gamma-encoded rgb of each colour map stop.
    pub colormap: [[f32; 4]; COLORMAP_LEN],
}

/// The `Blit` uniform of view3d.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
struct BlitUniforms {
    uv_min: [f32; 2],
    uv_max: [f32; 2],
}

/// Pipelines shared by every 3D view, kept once in egui_wgpu's callback resources, plus each view's
/// own resources by view id.
pub struct SharedGpu {
    scene_layout: wgpu::BindGroupLayout,
    blit_layout: wgpu::BindGroupLayout,
    surface_pipeline: wgpu::RenderPipeline,
    wire_pipeline: wgpu::RenderPipeline,
    blit_pipeline: wgpu::RenderPipeline,
    sampler: wgpu::Sampler,
    views: HashMap<u64, ViewGpu>,
}

struct ViewGpu {
    scene_uniforms: wgpu::Buffer,
    scene_bind_group: wgpu::BindGroup,
    blit_uniforms: wgpu::Buffer,
    /// Version of the mesh in `mesh`; 0 is "never uploaded".
    mesh_version: u64,
    mesh: Option<MeshBuffers>,
    target: Option<Target>,
}

/// The offscreen image of one view; the textures are kept with their views for their lifetime.
struct Target {
    size: [u32; 2],
    _color: wgpu::Texture,
    color_view: wgpu::TextureView,
    _depth: wgpu::Texture,
    depth_view: wgpu::TextureView,
    blit_bind_group: wgpu::BindGroup,
}

/// Creates the shared pipelines unless another view already did.
pub fn register(render_state: &egui_wgpu::RenderState) {
    let mut renderer = render_state.renderer.write();
    if !renderer.callback_resources.contains::<SharedGpu>() {
        let shared = SharedGpu::new(&render_state.device, render_state.target_format);
        renderer.callback_resources.insert(shared);
    }
}

impl SharedGpu {
    /// Removes a view's resources (when its widget is dropped).
    pub fn remove_view(&mut self, view_id: u64) {
        self.views.remove(&view_id);
    }

    fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat) -> Self {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("view3d"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../view3d.wgsl").into()),
        });
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("view3d_scene"),
            entries: &[uniform_entry(
                0,
                wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                size_of::<SceneUniforms>(),
            )],
        });
        let blit_layout = blit_layout(device);
        let scene_pipeline_layout = pipeline_layout(device, "view3d_scene", &scene_layout);
        let mesh = MeshPipeline {
            device,
            module: &module,
            layout: &scene_pipeline_layout,
        };
        let surface_pipeline = mesh.build(
            "view3d_surface",
            ("vs_surface", "fs_surface"),
            wgpu::PrimitiveTopology::TriangleList,
            wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                // Pushed back a little so the wireframe drawn on the same surface wins the depth test.
                bias: wgpu::DepthBiasState {
                    constant: 2,
                    slope_scale: 2.0,
                    clamp: 0.0,
                },
            },
            None,
        );
        let wire_pipeline = mesh.build(
            "view3d_wire",
            ("vs_wire", "fs_wire"),
            wgpu::PrimitiveTopology::LineList,
            wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::LessEqual),
                stencil: Default::default(),
                bias: Default::default(),
            },
            Some(wgpu::BlendState::ALPHA_BLENDING),
        );
        let blit_pipeline = blit_pipeline(device, &module, &blit_layout, target_format);
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("view3d_image"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        Self {
            scene_layout,
            blit_layout,
            surface_pipeline,
            wire_pipeline,
            blit_pipeline,
            sampler,
            views: HashMap::new(),
        }
    }
}

/// The blit's bindings: the view's colour image, its sampler and where it goes on screen.
fn blit_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("view3d_blit"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    multisampled: false,
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 2,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
            uniform_entry(3, wgpu::ShaderStages::VERTEX, size_of::<BlitUniforms>()),
        ],
    })
}

fn pipeline_layout(device: &wgpu::Device, label: &str, bindings: &wgpu::BindGroupLayout) -> wgpu::PipelineLayout {
    device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(bindings)],
        immediate_size: 0,
    })
}

/// What the mesh's pipelines (surface and wireframe) share: the shader and the scene's bindings.
struct MeshPipeline<'a> {
    device: &'a wgpu::Device,
    module: &'a wgpu::ShaderModule,
    layout: &'a wgpu::PipelineLayout,
}

impl MeshPipeline<'_> {
    /// A pipeline drawing the mesh's vertices into the view's own colour and depth textures.
    fn build(
        &self,
        label: &str,
        (vertex_entry, fragment_entry): (&str, &str),
        topology: wgpu::PrimitiveTopology,
        depth: wgpu::DepthStencilState,
        blend: Option<wgpu::BlendState>,
    ) -> wgpu::RenderPipeline {
        let vertex_layout = wgpu::VertexBufferLayout {
            array_stride: size_of::<GpuVertex>() as wgpu::BufferAddress,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32],
        };
        self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(label),
            layout: Some(self.layout),
            vertex: wgpu::VertexState {
                module: self.module,
                entry_point: Some(vertex_entry),
                compilation_options: Default::default(),
                buffers: &[Some(vertex_layout)],
            },
            primitive: wgpu::PrimitiveState {
                topology,
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(depth),
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: self.module,
                entry_point: Some(fragment_entry),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: COLOR_FORMAT,
                    blend,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    }
}

/// The pipeline that copies the view's image into egui's pass, in `target_format`.
fn blit_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    bindings: &wgpu::BindGroupLayout,
    target_format: wgpu::TextureFormat,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("view3d_blit"),
        layout: Some(&pipeline_layout(device, "view3d_blit", bindings)),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_blit"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        // egui's pass has no depth attachment and, with eframe's default settings, one sample.
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(if target_format.is_srgb() {
                "fs_blit_linear"
            } else {
                "fs_blit_gamma"
            }),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: target_format,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

fn uniform_entry(binding: u32, visibility: wgpu::ShaderStages, size: usize) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: wgpu::BufferSize::new(size as u64),
        },
        count: None,
    }
}

impl ViewGpu {
    fn new(device: &wgpu::Device, scene_layout: &wgpu::BindGroupLayout) -> Self {
        let scene_uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("view3d_scene"),
            size: size_of::<SceneUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let scene_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("view3d_scene"),
            layout: scene_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: scene_uniforms.as_entire_binding(),
            }],
        });
        let blit_uniforms = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("view3d_blit"),
            size: size_of::<BlitUniforms>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Self {
            scene_uniforms,
            scene_bind_group,
            blit_uniforms,
            mesh_version: 0,
            mesh: None,
            target: None,
        }
    }
}

/// One frame of one view: everything `prepare` needs, built by the widget each frame.
pub struct ViewCallback {
    pub view_id: u64,
    /// Uploaded when `mesh_version` differs from the one on the GPU.
    pub mesh: Option<Arc<Mesh>>,
    pub mesh_version: u64,
    pub uniforms: SceneUniforms,
    pub wireframe: bool,
    /// The widget's rect, points.
    pub rect: egui::Rect,
    /// Gamma-encoded background.
    pub background: egui::Color32,
}

/// Pixel size of `rect`, rounded as egui rounds paint-callback viewports.
pub fn size_in_pixels(rect: egui::Rect, pixels_per_point: f32) -> [u32; 2] {
    let side = |min: f32, max: f32| {
        // `as` saturates, and NaN.max(0) is 0: an empty or broken rect gives 0.
        ((max * pixels_per_point).round() - (min * pixels_per_point).round()).max(0.0) as u32
    };
    [side(rect.min.x, rect.max.x), side(rect.min.y, rect.max.y)]
}

impl egui_wgpu::CallbackTrait for ViewCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        screen: &egui_wgpu::ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        let Some(shared) = resources.get_mut::<SharedGpu>() else {
            return Vec::new();
        };
        let view = shared
            .views
            .entry(self.view_id)
            .or_insert_with(|| ViewGpu::new(device, &shared.scene_layout));

        let size = size_in_pixels(self.rect, screen.pixels_per_point);
        let max_side = device.limits().max_texture_dimension_2d;
        if size[0] == 0 || size[1] == 0 || size[0] > max_side || size[1] > max_side {
            view.target = None;
            return Vec::new();
        }
        if view.mesh_version != self.mesh_version {
            view.mesh = self.mesh.as_deref().and_then(|m| MeshBuffers::new(device, m));
            view.mesh_version = self.mesh_version;
        }
        if view.target.as_ref().map(|t| t.size) != Some(size) {
            view.target = Some(Target::new(
                device,
                size,
                &shared.blit_layout,
                &shared.sampler,
                &view.blit_uniforms,
            ));
        }
        queue.write_buffer(&view.scene_uniforms, 0, bytemuck::bytes_of(&self.uniforms));
        queue.write_buffer(
            &view.blit_uniforms,
            0,
            bytemuck::bytes_of(&visible_uv(self.rect, screen.pixels_per_point, screen.size_in_pixels)),
        );

        let Some(target) = &view.target else {
            return Vec::new();
        };
        let [r, g, b, _] = self.background.to_array().map(|c| f64::from(c) / 255.0);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("view3d_scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &target.color_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 1.0 }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        if let Some(mesh) = &view.mesh {
            pass.set_bind_group(0, &view.scene_bind_group, &[]);
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_pipeline(&shared.surface_pipeline);
            pass.set_index_buffer(mesh.triangles.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..mesh.triangle_index_count, 0, 0..1);
            if self.wireframe && mesh.line_index_count > 0 {
                pass.set_pipeline(&shared.wire_pipeline);
                pass.set_index_buffer(mesh.lines.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..mesh.line_index_count, 0, 0..1);
            }
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        let target = resources
            .get::<SharedGpu>()
            .and_then(|shared| Some((shared, shared.views.get(&self.view_id)?.target.as_ref()?)));
        if let Some((shared, target)) = target {
            render_pass.set_pipeline(&shared.blit_pipeline);
            render_pass.set_bind_group(0, &target.blit_bind_group, &[]);
            render_pass.draw(0..3, 0..1);
        }
    }
}

impl Target {
    fn new(
        device: &wgpu::Device,
        [width, height]: [u32; 2],
        blit_layout: &wgpu::BindGroupLayout,
        sampler: &wgpu::Sampler,
        blit_uniforms: &wgpu::Buffer,
    ) -> Self {
        let texture = |label: &str, format: wgpu::TextureFormat, usage: wgpu::TextureUsages| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width,
                    height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = texture(
            "view3d_color",
            COLOR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let depth = texture("view3d_depth", DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let color_view = color.create_view(&Default::default());
        let depth_view = depth.create_view(&Default::default());
        let blit_bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("view3d_blit"),
            layout: blit_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&color_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: blit_uniforms.as_entire_binding(),
                },
            ],
        });
        Self {
            size: [width, height],
            _color: color,
            color_view,
            _depth: depth,
            depth_view,
            blit_bind_group,
        }
    }
}

/// The part of the view's image inside the viewport egui sets for the callback, which is clamped to
/// the screen: a view partly off screen shows its visible part unsquashed.
fn visible_uv(rect: egui::Rect, pixels_per_point: f32, screen: [u32; 2]) -> BlitUniforms {
    let full = [rect.min.x, rect.min.y, rect.max.x, rect.max.y].map(|e| (e * pixels_per_point).round());
    let shown = ViewportInPixels::from_points(&rect, pixels_per_point, screen);
    let (width, height) = ((full[2] - full[0]).max(1.0), (full[3] - full[1]).max(1.0));
    let u = |px: f32| (px - full[0]) / width;
    let v = |px: f32| (px - full[1]) / height;
    BlitUniforms {
        uv_min: [u(shown.left_px as f32), v(shown.top_px as f32)],
        uv_max: [
            u((shown.left_px + shown.width_px) as f32),
            v((shown.top_px + shown.height_px) as f32),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visible_uv_is_whole_image_on_screen_and_the_visible_part_off_screen() {
        let rect = egui::Rect::from_min_size(egui::pos2(10.0, 20.0), egui::vec2(100.0, 50.0));
        let whole = visible_uv(rect, 2.0, [1000, 1000]);
        assert_eq!((whole.uv_min, whole.uv_max), ([0.0, 0.0], [1.0, 1.0]));
        // Screen 160 px wide at 2 px/pt: the view spans 20…220 px, so 70 % of it shows.
        let clipped = visible_uv(rect, 2.0, [160, 1000]);
        assert!((clipped.uv_max[0] - 0.7).abs() < 1e-6, "{clipped:?}");
        assert_eq!(size_in_pixels(rect, 2.0), [200, 100]);
        assert_eq!(size_in_pixels(egui::Rect::NOTHING, 1.0), [0, 0]);
    }
}
