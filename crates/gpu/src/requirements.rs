//! What the kernel needs of an adapter: compute shaders, its storage
//! buffers and sampled textures per stage (counted from the binding
//! table), textures as wide as a texel row, a writable output format and
//! its workgroup shape. [`crate::context`] chooses among the adapters that
//! pass; `raygate info` prints why the others do not.

use wgpu::Adapter;

use crate::bindings::{KERNEL_SAMPLED_TEXTURES, KERNEL_STORAGE_BUFFERS, OUTPUT_FORMAT, TEXEL_ROW};

/// Why an adapter cannot run the kernel, if it cannot.
pub fn unsuitable_reason(adapter: &Adapter) -> Option<String> {
    let limits = adapter.limits();
    let downlevel = adapter.get_downlevel_capabilities();
    let mut reasons = Vec::new();
    if !downlevel
        .flags
        .contains(wgpu::DownlevelFlags::COMPUTE_SHADERS)
    {
        reasons.push("no compute shaders".to_string());
    }
    if limits.max_storage_buffers_per_shader_stage < KERNEL_STORAGE_BUFFERS {
        reasons.push(format!(
            "max_storage_buffers_per_shader_stage is {} (the kernel needs {KERNEL_STORAGE_BUFFERS})",
            limits.max_storage_buffers_per_shader_stage
        ));
    }
    if limits.max_sampled_textures_per_shader_stage < KERNEL_SAMPLED_TEXTURES {
        reasons.push(format!(
            "max_sampled_textures_per_shader_stage is {} (the kernel needs {KERNEL_SAMPLED_TEXTURES})",
            limits.max_sampled_textures_per_shader_stage
        ));
    }
    if limits.max_texture_dimension_2d < TEXEL_ROW {
        reasons.push(format!(
            "max_texture_dimension_2d is {} (the kernel's scene textures are {TEXEL_ROW} texels wide)",
            limits.max_texture_dimension_2d
        ));
    }
    if limits.max_storage_textures_per_shader_stage < 1 {
        reasons.push("no storage textures in compute shaders".to_string());
    }
    let (wx, wy) = crate::shader::WORKGROUP_SIZE;
    if limits.max_compute_workgroup_size_x < wx
        || limits.max_compute_workgroup_size_y < wy
        || limits.max_compute_invocations_per_workgroup < wx * wy
    {
        reasons.push(format!("workgroups of {wx}x{wy} are not supported"));
    }
    let format = adapter.get_texture_format_features(OUTPUT_FORMAT);
    if !format
        .allowed_usages
        .contains(wgpu::TextureUsages::STORAGE_BINDING)
    {
        reasons.push(format!("{OUTPUT_FORMAT:?} cannot be a storage texture"));
    }
    if reasons.is_empty() {
        None
    } else {
        Some(reasons.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use crate::bindings::{KERNEL_SAMPLED_TEXTURES, KERNEL_STORAGE_BUFFERS, TEXEL_ROW};

    /// A browser gives what WebGPU's default limits promise, and often no
    /// more: the kernel must run within them, or pages on such adapters
    /// would have nothing to show.
    #[test]
    fn the_kernel_fits_webgpus_default_limits() {
        let defaults = wgpu::Limits::default();
        assert!(KERNEL_STORAGE_BUFFERS <= defaults.max_storage_buffers_per_shader_stage);
        assert!(KERNEL_SAMPLED_TEXTURES <= defaults.max_sampled_textures_per_shader_stage);
        assert!(TEXEL_ROW <= defaults.max_texture_dimension_2d);
        let (wx, wy) = crate::shader::WORKGROUP_SIZE;
        assert!(wx * wy <= defaults.max_compute_invocations_per_workgroup);
        assert!(wx <= defaults.max_compute_workgroup_size_x);
        assert!(wy <= defaults.max_compute_workgroup_size_y);
        assert!(defaults.max_storage_textures_per_shader_stage >= 1);
    }
}
