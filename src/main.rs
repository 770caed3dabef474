//! raygate: real-time ray-traced portals.

mod cli;
mod info;
mod play;
mod query;
mod render;

use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = cli::Cli::parse();
    let result = match &cli.command {
        cli::Command::Render(args) => render::run(args),
        cli::Command::Ray(args) => query::run_ray(args),
        cli::Command::Walk(args) => query::run_walk(args),
        cli::Command::Info { backend } => info::run(backend.clone()),
        cli::Command::Play(a) => play::run(play::PlayOptions {
            level: a.level.clone(),
            width: a.width,
            height: a.height,
            frames: a.frames,
            screenshot: a.screenshot.clone(),
            backend: a.backend.clone(),
            max_hops: a.max_hops,
        }),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
