//! docs/cli.md cannot drift from the command line: every flag of every
//! command, and every script command, that `--help` shows is documented
//! there, and `play --help` names every command the script parser takes.

use clap::CommandFactory;

use super::Cli;
use play::script::COMMANDS;

fn docs() -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/cli.md");
    std::fs::read_to_string(path).expect("docs/cli.md")
}

#[test]
fn every_flag_of_every_command_is_documented() {
    let docs = docs();
    let cli = Cli::command();
    let mut missing = Vec::new();
    for command in cli.get_subcommands() {
        let name = command.get_name();
        if !docs.contains(&format!("raygate {name}")) {
            missing.push(format!("the command {name}"));
        }
        for arg in command.get_arguments() {
            if let Some(long) = arg.get_long()
                && long != "help"
                && !docs.contains(&format!("--{long}"))
            {
                missing.push(format!("{name} --{long}"));
            }
        }
    }
    assert!(missing.is_empty(), "docs/cli.md lacks {missing:?}");
}

#[test]
fn every_script_command_is_in_the_help_and_the_docs() {
    let docs = docs();
    let help = Cli::command()
        .find_subcommand_mut("play")
        .expect("play")
        .render_long_help()
        .to_string();
    for (name, _, _, usage) in COMMANDS {
        assert!(help.contains(usage), "play --help lacks {usage:?}");
        assert!(
            docs.contains(&format!("`{name}")),
            "docs/cli.md lacks the script command {name}"
        );
    }
}

#[test]
fn the_table_is_the_parser() {
    // Each command with its least count of arguments parses or is refused
    // for its values, never as unknown; a name not in the table is unknown.
    for (name, least, _, _) in COMMANDS {
        let line = std::iter::once(name)
            .chain(std::iter::repeat_n("1", least))
            .collect::<Vec<_>>()
            .join(" ");
        if let Err(e) = play::script::parse(&line, std::path::Path::new("s.txt")) {
            assert!(!e.to_string().contains("unknown command"), "{line}: {e}");
        }
    }
    let e = play::script::parse("fly 1", std::path::Path::new("s.txt")).unwrap_err();
    assert!(e.to_string().contains("unknown command"), "{e}");
}
