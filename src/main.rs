//! raygate: real-time ray-traced portals.

mod check;
mod cli;
mod convert;
mod info;
mod pixel;
mod preset;
mod progress;
mod query;
mod render;
mod validate;

use anyhow::Context;
use clap::Parser;

fn main() -> std::process::ExitCode {
    gpu::probes::quiet_platform_probes();
    ignore_file_size_signal();
    play::warnings::install();
    match run(&cli::Cli::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// A write past the file-size limit (`ulimit -f`) raises `SIGXFSZ`, whose
/// default kills the process before the write can fail: the temporary file
/// would stay behind and nothing be reported. Ignored, the write fails with
/// "File too large", which is reported and cleaned up like any error.
fn ignore_file_size_signal() {
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to SIG_IGN installs no
    // handler and runs before any other thread exists.
    unsafe {
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
}

fn run(cli: &cli::Cli) -> anyhow::Result<()> {
    match &cli.command {
        cli::Command::Render(args) => render::run(args),
        cli::Command::Ray(args) => match args.pixel {
            Some(pixel) => pixel::run(args, pixel),
            None => query::run_ray(args),
        },
        cli::Command::Walk(args) => query::run_walk(args),
        cli::Command::Check(args) => check::run(args),
        cli::Command::Convert(args) => convert::run(args),
        cli::Command::Info { backend } => info::run(backend.clone()),
        cli::Command::Play(a) => {
            // Before the window opens, not after the frames.
            if let Some(path) = &a.screenshot {
                play::output::check_target(path, "--screenshot")?;
            }
            let script = match &a.script {
                Some(path) => Some(play::script::load(path)?),
                None => None,
            };
            let settings = trace::RenderSettings {
                width: a.width,
                height: a.height,
                max_hops: a.max_hops,
                ..Default::default()
            };
            trace::limits::check(&settings, (a.width, a.height))
                .with_context(|| format!("--width {} --height {}", a.width, a.height))?;
            play::run(play::PlayOptions {
                level: a.level.clone(),
                width: a.width,
                height: a.height,
                frames: a.frames,
                screenshot: a.screenshot.clone(),
                backend: a.backend.clone(),
                max_hops: a.max_hops,
                renderer: a.renderer,
                resolution: play::dynres::resolution(
                    a.scale,
                    a.target_ms,
                    script.is_some() || a.screenshot.is_some(),
                ),
                max_samples: play::progressive::max_samples(
                    a.max_samples,
                    script.is_some() || a.screenshot.is_some(),
                ),
                script,
                forced: (a.cpu, a.gpu),
                hud: true,
            })
        }
    }
}
