//! The GPU side of a picture: sphere impostors drawn into a supersampled colour + depth target
//! (render_particles.wgsl), averaged into the picture (render_resolve.wgsl), with the colour
//! range taken on the GPU (render_field.wgsl). Particles hidden behind others are left out of
//! the draw first (render_cull.wgsl, exact: the picture does not change). Pipelines and targets
//! are made once per renderer; a picture reads back only its pixels and the 8-byte range.

use super::camera::View;
use super::colormap;
use crate::error::GpuError;
use crate::gpu::{buffers, groups, shaders, GpuContext};
use crate::scene::{BoundaryDisplay, Render, RenderField};
use crate::sim::fields::{self, Fields, ViewValue};
use crate::sim::{state, Reduce};
use bytemuck::{Pod, Zeroable};

const COLOUR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// The side of a culling tile (picture pixels).
const TILE_PX: u32 = 2;

/// shaders/shared/render.wgsl `RenderUniform`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct RenderUniform {
    pub view_proj: [[f32; 4]; 4],
    pub eye: [f32; 4],
    pub forward: [f32; 4],
    pub right: [f32; 4],
    pub up: [f32; 4],
    pub light: [f32; 4],
    pub clip: [f32; 4],
    pub solid: [f32; 4],
    pub flags: [u32; 4],
    pub lens: [f32; 4],
    pub depth: [f32; 4],
}

/// shaders/render_cull.wgsl `CullParams`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct CullParams {
    pub n: u32,
    pub occludes: u32,
    pub pad: [u32; 2],
}

/// shaders/render_field.wgsl `FieldParams`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct FieldParams {
    pub n: u32,
    /// 0: |xyz| of a 16-byte field, 1: the DFSPH pressure, 2: one component of a field.
    pub op: u32,
    /// f32 per particle of the field, and the component (op 2).
    pub words: u32,
    pub component: u32,
    /// The pressure's rest density (op 1).
    pub divisor: f32,
    pub radius: f32,
    /// The automatic range's cut at each end, a fraction of n.
    pub clip: f32,
    /// 1: each fluid particle drawn at its own radius, a quarter of its support radius
    /// (pos.w, volume contraction), instead of `radius`.
    pub own_radius: u32,
}

impl FieldParams {
    /// Component 0 of one f32 per particle, drawn at `radius` (m).
    pub fn new(n: u32, radius: f32) -> FieldParams {
        FieldParams {
            n,
            op: 2,
            words: 1,
            component: 0,
            divisor: 1.0,
            radius,
            clip: 0.0,
            own_radius: 0,
        }
    }

    /// How the field pass computes a view's value (reduced for a vector view), or None where
    /// it has no such form.
    pub fn of(view: &ViewValue, reduce: Reduce, n: u32, radius: f32) -> Option<FieldParams> {
        let base = FieldParams::new(n, radius);
        Some(match (view, reduce) {
            (ViewValue::Vector(_), Reduce::Magnitude) => FieldParams { op: 0, ..base },
            (ViewValue::Vector(_), Reduce::Component(c)) => FieldParams {
                words: 4,
                component: c as u32,
                ..base
            },
            (
                ViewValue::Scalar {
                    words, component, ..
                },
                Reduce::Value,
            ) => FieldParams {
                words: *words,
                component: *component,
                ..base
            },
            (ViewValue::RestDensity { scale, dim, .. }, Reduce::Value) => FieldParams {
                op: 3,
                words: *dim,
                divisor: *scale,
                ..base
            },
            (ViewValue::Pressure { rest_density, .. }, Reduce::Value) => FieldParams {
                op: 1,
                divisor: *rest_density,
                ..base
            },
            _ => return None,
        })
    }
}

/// shaders/render_resolve.wgsl `ResolveParams`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ResolveParams {
    pub width: u32,
    pub height: u32,
    pub ss: u32,
    pub pad: u32,
}

/// Particles ready to draw: positions (vec4, w unused) and (value, radius) pairs.
pub struct ParticleSet {
    pub n: u32,
    draw: wgpu::BindGroup,
    range: wgpu::BindGroup,
    /// Records the tiles this set hides (opaque sets only).
    occlude: Option<wgpu::BindGroup>,
    /// Decides which particles are drawn.
    cull: wgpu::BindGroup,
    /// 1 per drawn particle, 0 per particle left out.
    visible: wgpu::Buffer,
    /// For a live set: the pass that fills `values` from the simulation's buffers.
    field: Option<(FieldPass, wgpu::BindGroup)>,
    _buffers: Vec<wgpu::Buffer>,
}

/// What the GPU hands back for one picture.
pub struct RawPicture {
    /// Packed RGBA8, rows top to bottom.
    pub pixels: Vec<u8>,
    /// The colour range used.
    pub range: [f32; 2],
}

pub struct Renderer {
    pub settings: Render,
    pub view: View,
    pub table: Vec<[f32; 4]>,
    /// Leave hidden particles out of the draw (default on; the picture is the same either way).
    pub culling: bool,
    width: u32,
    height: u32,
    occlude: wgpu::ComputePipeline,
    cull: wgpu::ComputePipeline,
    /// Per culling tile, the nearest occluder (render_cull.wgsl).
    occluders: wgpu::Buffer,
    draw: wgpu::RenderPipeline,
    draw_faint: wgpu::RenderPipeline,
    field: wgpu::ComputePipeline,
    wall_field: wgpu::ComputePipeline,
    value_range: wgpu::ComputePipeline,
    resolve: wgpu::ComputePipeline,
    resolve_bg: wgpu::BindGroup,
    colour_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    pixels: wgpu::Buffer,
    lut: wgpu::Buffer,
    range: wgpu::Buffer,
    fluid_uniform: wgpu::Buffer,
    boundary_uniform: wgpu::Buffer,
    readback: buffers::Readback,
    _keep: Vec<wgpu::Buffer>,
}

/// Which uniform a set is drawn with.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum SetKind {
    Fluid,
    Boundary,
}

/// The pass that fills a live set's values (shaders/render_field.wgsl).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum FieldPass {
    /// `field`: the fluid's field.
    Fluid,
    /// `wall_field`: the conducting walls' temperature or liquid fraction, and the grey set's
    /// radii.
    Walls,
}

impl Renderer {
    /// A renderer for `settings` (already checked) over a `dim`-dimensional domain lo..hi.
    pub fn new(
        ctx: &GpuContext,
        settings: &Render,
        dim: u32,
        lo: glam::DVec3,
        hi: glam::DVec3,
    ) -> Result<Renderer, GpuError> {
        let [width, height] = settings.size;
        let max = ctx.limits.max_texture_dimension_2d;
        // fewer samples where the supersampled target would exceed the adapter's textures
        let ss = (1..=settings.supersample)
            .rev()
            .find(|s| width * s <= max && height * s <= max)
            .ok_or(GpuError::Limit {
                what: format!("a {width} x {height} picture"),
                needed: width.max(height) as u64,
                limit: max as u64,
                unit: "pixels",
                limit_name: "max_texture_dimension_2d",
                adapter: ctx.info.name.clone(),
                hint: "ask for a smaller render.size".into(),
            })?;
        let view = View::new(&settings.camera, dim, lo, hi, width as f64 / height as f64);
        let mut source = shaders::source("render_particles");
        if ctx.early_depth_test {
            source = source.replace("// EARLY_DEPTH_TEST", "@early_depth_test(greater_equal) //");
        }
        let module = ctx
            .device
            .create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("render_particles"),
                source: wgpu::ShaderSource::Wgsl(source.into()),
            });
        // opaque particles write depth; faint boundary particles blend over what is drawn
        let pipeline = |faint: bool| {
            ctx.device
                .create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                    label: Some(if faint {
                        "render_particles.faint"
                    } else {
                        "render_particles"
                    }),
                    layout: None,
                    vertex: wgpu::VertexState {
                        module: &module,
                        entry_point: Some("vs"),
                        compilation_options: Default::default(),
                        buffers: &[],
                    },
                    primitive: wgpu::PrimitiveState::default(),
                    depth_stencil: Some(wgpu::DepthStencilState {
                        format: DEPTH_FORMAT,
                        depth_write_enabled: Some(!faint),
                        depth_compare: Some(wgpu::CompareFunction::Less),
                        stencil: Default::default(),
                        bias: Default::default(),
                    }),
                    multisample: Default::default(),
                    fragment: Some(wgpu::FragmentState {
                        module: &module,
                        entry_point: Some("fs"),
                        compilation_options: Default::default(),
                        targets: &[Some(wgpu::ColorTargetState {
                            format: COLOUR_FORMAT,
                            blend: faint.then_some(wgpu::BlendState::ALPHA_BLENDING),
                            write_mask: wgpu::ColorWrites::COLOR,
                        })],
                    }),
                    multiview_mask: None,
                    cache: None,
                })
        };
        let draw = pipeline(false);
        let draw_faint = pipeline(true);
        let target = |label, format, usage| {
            ctx.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size: wgpu::Extent3d {
                    width: width * ss,
                    height: height * ss,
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
        let colour = target(
            "render.colour",
            COLOUR_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let depth = target(
            "render.depth",
            DEPTH_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let colour_view = colour.create_view(&Default::default());
        let depth_view = depth.create_view(&Default::default());
        let pixels =
            buffers::storage_zeroed(ctx, "render.pixels", width as u64 * height as u64 * 4);
        let resolve = shaders::pipeline(ctx, "render_resolve", "main");
        let resolve_params = buffers::uniform(
            ctx,
            "render.resolve_params",
            &ResolveParams {
                width,
                height,
                ss,
                pad: 0,
            },
        );
        let resolve_bg = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("render_resolve"),
            layout: &resolve.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: resolve_params.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&colour_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: pixels.as_entire_binding(),
                },
            ],
        });
        let table = colormap::table(settings.colormap);
        let lut = buffers::storage(ctx, "render.colormap", &table);
        // a fixed range is written once; an automatic one by value_range on every picture
        let range = match settings.range {
            Some([lo, hi]) => buffers::storage(ctx, "render.range", &[lo as f32, hi as f32]),
            None => buffers::storage_zeroed(ctx, "render.range", 8),
        };
        let grey = [0.55f32, 0.55, 0.58];
        // faint boundary particles: 15 % opaque
        let alpha = match settings.boundary {
            BoundaryDisplay::Faint => 0.15,
            _ => 1.0,
        };
        let tiles = [width.div_ceil(TILE_PX), height.div_ceil(TILE_PX)];
        let occluders = buffers::storage_zeroed(
            ctx,
            "render.occluders",
            tiles[0] as u64 * tiles[1] as u64 * 4,
        );
        let uniform = |solid: Option<[f32; 3]>| -> RenderUniform {
            let v = &view;
            let light = (-v.forward + v.up * 0.6 + v.right * 0.3).normalize();
            let clip = match &settings.clip {
                Some(c) => {
                    let n = glam::DVec3::new(c.normal[0], c.normal[1], c.normal[2]).normalize();
                    let p = glam::DVec3::new(c.point[0], c.point[1], c.point[2]);
                    [n.x as f32, n.y as f32, n.z as f32, -n.dot(p) as f32]
                }
                None => [0.0, 0.0, 0.0, -1.0],
            };
            let s = solid.unwrap_or([0.0; 3]);
            RenderUniform {
                view_proj: v.view_proj.to_cols_array_2d(),
                eye: v.eye.extend(if v.perspective { 1.0 } else { 0.0 }).into(),
                forward: v.forward.extend(0.0).into(),
                right: v.right.extend(0.0).into(),
                up: v.up.extend(0.0).into(),
                light: light.extend(0.0).into(),
                clip,
                solid: [s[0], s[1], s[2], if solid.is_some() { alpha } else { 0.0 }],
                flags: [
                    (settings.shading && dim == 3) as u32,
                    tiles[0],
                    tiles[1],
                    TILE_PX,
                ],
                lens: [v.half.x, v.half.y, width as f32, height as f32],
                depth: [v.near, v.far, 0.0, 0.0],
            }
        };
        let fluid_uniform = buffers::uniform(ctx, "render.fluid", &uniform(None));
        let boundary_uniform = buffers::uniform(ctx, "render.boundary", &uniform(Some(grey)));
        Ok(Renderer {
            settings: settings.clone(),
            view,
            table,
            culling: true,
            width,
            height,
            occlude: shaders::pipeline(ctx, "render_cull", "occlude"),
            cull: shaders::pipeline(ctx, "render_cull", "cull"),
            occluders,
            draw,
            draw_faint,
            field: shaders::pipeline(ctx, "render_field", "field"),
            wall_field: shaders::pipeline(ctx, "render_field", "wall_field"),
            value_range: shaders::pipeline(ctx, "render_field", "value_range"),
            resolve,
            resolve_bg,
            colour_view,
            depth_view,
            pixels,
            lut,
            range,
            fluid_uniform,
            boundary_uniform,
            readback: buffers::Readback::new(),
            _keep: vec![resolve_params],
        })
    }

    fn set(
        &self,
        ctx: &GpuContext,
        kind: SetKind,
        n: u32,
        pos: &wgpu::Buffer,
        values: wgpu::Buffer,
        field: Option<(FieldParams, [&wgpu::Buffer; 3])>,
    ) -> ParticleSet {
        let uniform = match kind {
            SetKind::Fluid => &self.fluid_uniform,
            SetKind::Boundary => &self.boundary_uniform,
        };
        // each pipeline has its own derived layout
        let pipeline =
            if kind == SetKind::Boundary && self.settings.boundary == BoundaryDisplay::Faint {
                &self.draw_faint
            } else {
                &self.draw
            };
        let visible = buffers::storage_zeroed(ctx, "render.visible", n as u64 * 4);
        let draw = buffers::bind_layout(
            ctx,
            &pipeline.get_bind_group_layout(0),
            "render.draw",
            &[
                (0, uniform),
                (1, pos),
                (2, &values),
                (3, &self.lut),
                (4, &self.range),
                (5, &visible),
            ],
        );
        let occludes = kind == SetKind::Fluid || self.settings.boundary == BoundaryDisplay::Shown;
        let cp = buffers::uniform(
            ctx,
            "render.cull_params",
            &CullParams {
                n,
                occludes: occludes as u32,
                pad: [0; 2],
            },
        );
        let occlude = occludes.then(|| {
            buffers::bind(
                ctx,
                &self.occlude,
                "render.occlude",
                &[
                    (0, uniform),
                    (1, pos),
                    (2, &values),
                    (3, &self.occluders),
                    (5, &cp),
                ],
            )
        });
        let cull = buffers::bind(
            ctx,
            &self.cull,
            "render.cull",
            &[
                (0, uniform),
                (1, pos),
                (2, &values),
                (3, &self.occluders),
                (4, &visible),
                (5, &cp),
            ],
        );
        let fp = field.map(|f| f.0).unwrap_or(FieldParams::new(n, 0.0));
        let fp = FieldParams {
            clip: (self.settings.range_clip_percent / 100.0) as f32,
            ..fp
        };
        let fp = buffers::uniform(ctx, "render.field_params", &fp);
        let range = buffers::bind(
            ctx,
            &self.value_range,
            "render.value_range",
            &[(0, &fp), (5, &values), (6, &self.range)],
        );
        let field = field.map(|(_, [in0, in1, in2])| {
            let bg = buffers::bind(
                ctx,
                &self.field,
                "render.field",
                &[
                    (0, &fp),
                    (1, in0),
                    (2, in1),
                    (3, in2),
                    (4, pos),
                    (5, &values),
                ],
            );
            (FieldPass::Fluid, bg)
        });
        ParticleSet {
            n,
            draw,
            range,
            occlude,
            cull,
            visible,
            field,
            _buffers: vec![pos.clone(), values, fp, cp],
        }
    }

    /// The fluid of a running simulation, coloured on the GPU from its own buffers: the view
    /// `view` of its fields, reduced as `reduce`. None where the view has no GPU form.
    pub fn live_fluid(
        &self,
        ctx: &GpuContext,
        fields: &Fields,
        view: &fields::View,
        reduce: Reduce,
        radius: f32,
        own_radius: bool,
    ) -> Option<ParticleSet> {
        let n = fields.field(state::POS).entries as u32;
        let fp = FieldParams {
            own_radius: own_radius as u32,
            ..FieldParams::of(&view.value, reduce, n, radius)?
        };
        let values = buffers::storage_zeroed(ctx, "render.values", n as u64 * 8);
        let reads = view.reads();
        // a view reads one to three fields; the pass binds three
        let input = |k: usize| fields.buffer(reads.get(k).unwrap_or(&reads[0]));
        Some(self.set(
            ctx,
            SetKind::Fluid,
            n,
            fields.buffer(state::POS),
            values,
            Some((fp, [input(0), input(1), input(2)])),
        ))
    }

    /// The boundary particles of a running simulation, from its buffer (xyz, volume in w).
    pub fn live_boundary(
        &self,
        ctx: &GpuContext,
        pos: &wgpu::Buffer,
        n: u32,
        radius: f32,
    ) -> ParticleSet {
        let values = buffers::storage(ctx, "render.values", &vec![[0.0f32, radius]; n as usize]);
        self.set(ctx, SetKind::Boundary, n, pos, values, None)
    }

    /// The conducting walls of a running simulation coloured by the temperature or liquid
    /// fraction in `state` (the walls' thermal state), and the other walls as the grey set:
    /// (walls, grey boundary), both from the boundary's positions.
    pub fn live_walls(
        &self,
        ctx: &GpuContext,
        pos: &wgpu::Buffer,
        state: &wgpu::Buffer,
        n: u32,
        radius: f32,
    ) -> (ParticleSet, ParticleSet) {
        let values = buffers::storage_zeroed(ctx, "render.wall_values", n as u64 * 8);
        let grey = buffers::storage(ctx, "render.values", &vec![[0.0f32, radius]; n as usize]);
        let fp = buffers::uniform(
            ctx,
            "render.wall_field_params",
            &FieldParams {
                words: 4,
                // T, or the liquid fraction
                component: if self.settings.field == RenderField::Temperature {
                    0
                } else {
                    2
                },
                ..FieldParams::new(n, radius)
            },
        );
        let bg = buffers::bind(
            ctx,
            &self.wall_field,
            "render.wall_field",
            &[(0, &fp), (1, state), (5, &values), (8, &grey)],
        );
        let mut walls = self.set(ctx, SetKind::Fluid, n, pos, values, None);
        walls.field = Some((FieldPass::Walls, bg));
        walls._buffers.push(fp);
        let boundary = self.set(ctx, SetKind::Boundary, n, pos, grey, None);
        (walls, boundary)
    }

    /// Particles from the host: positions (m), the field's value and the radius (m) of each.
    pub fn upload(
        &self,
        ctx: &GpuContext,
        kind: SetKind,
        pos: &[[f32; 3]],
        values: &[[f32; 2]],
    ) -> ParticleSet {
        let p4: Vec<[f32; 4]> = pos.iter().map(|p| [p[0], p[1], p[2], 0.0]).collect();
        let pos_buf = buffers::storage(ctx, "render.positions", &p4);
        let values = buffers::storage(ctx, "render.values", values);
        self.set(ctx, kind, pos.len() as u32, &pos_buf, values, None)
    }

    /// Draws the fluid (coloured by its field), conducting walls coloured in the fluid's
    /// range (`walls`), and, unless hidden, the boundary.
    pub fn draw(
        &mut self,
        ctx: &GpuContext,
        fluid: &ParticleSet,
        walls: Option<&ParticleSet>,
        boundary: Option<&ParticleSet>,
    ) -> Result<RawPicture, GpuError> {
        let mut enc = ctx
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("render"),
            });
        let shown = self.settings.boundary != BoundaryDisplay::Hidden;
        let boundary = boundary.filter(|b| b.n > 0 && shown);
        // coloured walls are boundary too
        let walls = walls.filter(|_| shown);
        let sets: Vec<&ParticleSet> = std::iter::once(fluid)
            .chain(walls)
            .chain(boundary)
            .filter(|s| s.n > 0)
            .collect();
        enc.clear_buffer(&self.occluders, 0, None);
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            for s in &sets {
                if let Some((kind, bg)) = &s.field {
                    pass.set_pipeline(match kind {
                        FieldPass::Fluid => &self.field,
                        FieldPass::Walls => &self.wall_field,
                    });
                    pass.set_bind_group(0, bg, &[]);
                    pass.dispatch_workgroups(groups(s.n), 1, 1);
                }
            }
            if fluid.n > 0 && self.settings.range.is_none() {
                pass.set_pipeline(&self.value_range);
                pass.set_bind_group(0, &fluid.range, &[]);
                pass.dispatch_workgroups(1, 1, 1);
            }
            // every opaque set marks what it hides before any set is culled
            if self.culling {
                pass.set_pipeline(&self.occlude);
                for s in &sets {
                    if let Some(bg) = &s.occlude {
                        pass.set_bind_group(0, bg, &[]);
                        pass.dispatch_workgroups(groups(s.n), 1, 1);
                    }
                }
            }
            pass.set_pipeline(&self.cull);
            for s in &sets {
                pass.set_bind_group(0, &s.cull, &[]);
                pass.dispatch_workgroups(groups(s.n), 1, 1);
            }
        }
        {
            let [r, g, b] = self.settings.background;
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("render.particles"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.colour_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a: 1.0 }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.draw);
            for s in std::iter::once(fluid).chain(walls).filter(|s| s.n > 0) {
                pass.set_bind_group(0, &s.draw, &[]);
                pass.draw(0..6, 0..s.n);
            }
            if let Some(b) = boundary {
                if self.settings.boundary == BoundaryDisplay::Faint {
                    pass.set_pipeline(&self.draw_faint);
                }
                pass.set_bind_group(0, &b.draw, &[]);
                pass.draw(0..6, 0..b.n);
            }
        }
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            pass.set_pipeline(&self.resolve);
            pass.set_bind_group(0, &self.resolve_bg, &[]);
            pass.dispatch_workgroups(self.width.div_ceil(16), self.height.div_ceil(16), 1);
        }
        let bytes = self.width as u64 * self.height as u64 * 4;
        let mut out = self
            .readback
            .read(ctx, enc, &[(&self.pixels, bytes), (&self.range, 8)])?;
        let range: Vec<f32> = buffers::cast_vec(&out[1]);
        Ok(RawPicture {
            pixels: std::mem::take(&mut out[0]),
            range: [range[0], range[1]],
        })
    }

    /// How many particles of `set` the last picture drew (the rest were clipped, off screen,
    /// or hidden).
    pub fn drawn(&mut self, ctx: &GpuContext, set: &ParticleSet) -> Result<u32, GpuError> {
        let enc = ctx.device.create_command_encoder(&Default::default());
        let out = self
            .readback
            .read(ctx, enc, &[(&set.visible, set.n as u64 * 4)])?;
        let flags: Vec<u32> = buffers::cast_vec(&out[0]);
        Ok(flags.iter().take(set.n as usize).sum())
    }
}
