// Entry point: one invocation per pixel, the mean over its sample grid.

var<workgroup> group_rays: atomic<u32>;
var<workgroup> group_portal_pixels: atomic<u32>;

// The workgroup shape is the host's to choose (8x8 unless set otherwise;
// benches/workgroup.rs measures the alternatives).
override WORKGROUP_X: u32 = 8u;
override WORKGROUP_Y: u32 = 8u;

@compute @workgroup_size(WORKGROUP_X, WORKGROUP_Y)
fn main(@builtin(global_invocation_id) id: vec3<u32>, @builtin(local_invocation_index) lane: u32) {
    if lane == 0u {
        atomicStore(&group_rays, 0u);
        atomicStore(&group_portal_pixels, 0u);
    }
    workgroupBarrier();
    if id.x < frame.width && id.y < frame.height {
        let n = frame.samples_per_axis;
        var sum = vec3<f32>(0.0);
        var rays = 0u;
        var portal = false;
        for (var j = 0u; j < n; j += 1u) {
            for (var i = 0u; i < n; i += 1u) {
                let path = trace_path(primary_ray(id.x, id.y, i, j));
                sum += path.colour;
                rays += path.rays;
                portal = portal || (i == 0u && j == 0u && path.hops > 0u);
            }
        }
        let colour = clamp(sum / f32(n * n), vec3<f32>(0.0), vec3<f32>(1.0));
        textureStore(output, vec2<i32>(id.xy), vec4<f32>(colour, 1.0));
        atomicAdd(&group_rays, rays);
        atomicAdd(&group_portal_pixels, select(0u, 1u, portal));
    }
    workgroupBarrier();
    if lane == 0u {
        atomicAdd(&stats[0], atomicLoad(&group_rays));
        atomicAdd(&stats[1], atomicLoad(&group_portal_pixels));
    }
}
