// The 3D scene: lit, vertex-coloured triangles with a directional light, an ambient term and
// a shadow map (bilinear percentage-closer filtering). `vs_shadow` renders the shadow map's depth
// from the light; `vs_main` / `fs_main` draw the scene from the camera.

struct Globals {
    view_proj: mat4x4<f32>,
    light_view_proj: mat4x4<f32>,
    // Direction towards the light (xyz), unit length.
    light_dir: vec4<f32>,
    // x: ambient, y: shadow darkness (0 none .. 1 black), z: 0 (padding), w: one metre in the
    // shadow map's depth.
    params: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;
@group(1) @binding(0) var shadow_map: texture_depth_2d;
@group(1) @binding(1) var shadow_sampler: sampler_comparison;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) color: vec4<f32>,
    @location(2) light_clip: vec4<f32>,
};

@vertex
fn vs_shadow(in: VertexIn) -> @builtin(position) vec4<f32> {
    return globals.light_view_proj * vec4<f32>(in.position, 1.0);
}

@vertex
fn vs_main(in: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(in.position, 1.0);
    out.normal = in.normal;
    out.color = in.color;
    out.light_clip = globals.light_view_proj * vec4<f32>(in.position, 1.0);
    return out;
}

// How much of the light reaches this point: 1 lit, 0 in shadow.
fn light_visibility(light_clip: vec4<f32>, slope: f32) -> f32 {
    let ndc = light_clip.xyz / light_clip.w;
    let uv = vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5);
    if (any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || ndc.z > 1.0) {
        return 1.0;
    }
    // A bias of 1 to 4 cm that grows where the light grazes the surface, against shadow acne.
    let bias = (0.01 + 0.03 * slope) * globals.params.w;
    // One comparison tap; the linear comparison sampler filters 2x2 texels (bilinear PCF).
    return textureSampleCompareLevel(shadow_map, shadow_sampler, uv, ndc.z - bias);
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let l = globals.light_dir.xyz;
    let diffuse = max(dot(n, l), 0.0);
    let visibility = light_visibility(in.light_clip, 1.0 - diffuse);
    let ambient = globals.params.x;
    let shade = ambient + (1.0 - ambient) * diffuse * mix(1.0, visibility, globals.params.y);
    return vec4<f32>(in.color.rgb * shade, in.color.a);
}
