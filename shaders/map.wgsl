// The map picture on the GPU: one instance per shape of `render::map_shapes`, expanded to a
// quad. A rectangle covers its pixels fully; a capsule (a stroke, or a disc when both ends
// meet) covers a pixel by `half_width + 0.5 - distance` from the pixel centre to the segment,
// clamped to [0, 1]: the coverage rule of the CPU rasteriser, so both give the same picture.

struct Globals {
    // Picture size in pixels (xy).
    size_px: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

struct ShapeIn {
    // Rectangle: min.xy, max.xy in pixels. Capsule: a.xy, b.xy in pixels.
    @location(0) geometry: vec4<f32>,
    // x: half width in pixels, y: 0 rectangle, 1 capsule.
    @location(1) params: vec4<f32>,
    // Colour in 0..1, not premultiplied.
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) geometry: vec4<f32>,
    @location(1) @interpolate(flat) params: vec4<f32>,
    @location(2) @interpolate(flat) color: vec4<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32, shape: ShapeIn) -> VertexOut {
    var lo: vec2<f32>;
    var hi: vec2<f32>;
    if (shape.params.y < 0.5) {
        lo = shape.geometry.xy;
        hi = shape.geometry.zw;
    } else {
        // The capsule's bounding box plus the soft edge.
        let reach = shape.params.x + 1.0;
        lo = min(shape.geometry.xy, shape.geometry.zw) - vec2<f32>(reach);
        hi = max(shape.geometry.xy, shape.geometry.zw) + vec2<f32>(reach);
    }
    // Two triangles: corners 0 1 2, 2 1 3 of (lo.x lo.y) (hi.x lo.y) (lo.x hi.y) (hi.x hi.y).
    var corners = array<u32, 6>(0u, 1u, 2u, 2u, 1u, 3u);
    let corner = corners[index];
    let px = vec2<f32>(select(lo.x, hi.x, (corner & 1u) == 1u), select(lo.y, hi.y, (corner & 2u) == 2u));
    var out: VertexOut;
    out.clip = vec4<f32>(px.x / globals.size_px.x * 2.0 - 1.0, 1.0 - px.y / globals.size_px.y * 2.0, 0.0, 1.0);
    out.geometry = shape.geometry;
    out.params = shape.params;
    out.color = shape.color;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    var coverage = 1.0;
    if (in.params.y >= 0.5) {
        // Pixel centres are at +0.5, as on the CPU.
        let p = in.clip.xy;
        let a = in.geometry.xy;
        let d = in.geometry.zw - a;
        let length_sq = dot(d, d);
        var t = 0.0;
        if (length_sq > 0.0) {
            t = clamp(dot(p - a, d) / length_sq, 0.0, 1.0);
        }
        coverage = clamp(in.params.x + 0.5 - distance(p, a + t * d), 0.0, 1.0);
        if (coverage <= 0.0) {
            discard;
        }
    }
    return vec4<f32>(in.color.rgb, in.color.a * coverage);
}
