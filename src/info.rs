//! `raygate info`: the GPU adapters wgpu sees and the one raygate would use.

/// Prints every adapter on the requested backends, the chosen one's key
/// limits and features, and whether the kernel validates. No adapter is
/// not an error here: the report says how to get one.
pub fn run(backend: Option<String>) -> anyhow::Result<()> {
    // An unknown --backend / WGPU_BACKEND is a usage error.
    gpu::requested_backends(backend.as_deref())?;
    print!("{}", gpu::describe_adapters(backend.as_deref()));
    match gpu::shader::validate() {
        Ok(_) => println!(
            "kernel: {} bytes of WGSL, validates with naga",
            gpu::shader::kernel_source().len()
        ),
        Err(e) => println!("kernel: does NOT validate:\n{e}"),
    }
    Ok(())
}
