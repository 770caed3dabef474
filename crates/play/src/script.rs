//! `raygate play --script FILE`: commands replayed one per frame. The
//! whole file is parsed before the window opens, so a typo fails at once
//! with `file:line:column`, as the level parser reports.

use std::fmt;
use std::path::{Path, PathBuf};

use scene::{LinkMapping, Placement};

/// One scripted command.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Degrees; positive yaw turns right (level +Z becomes +X), positive
    /// pitch looks up.
    Turn {
        yaw: f64,
        pitch: f64,
    },
    /// Level units along the camera's forward, right and up: one travel step.
    Move {
        forward: f64,
        right: f64,
        up: f64,
    },
    /// Frames to render unchanged.
    Wait(u32),
    /// Prints the pose as `raygate walk`'s JSON, one line on stdout.
    Pose,
    /// Saves the frame rendered with the current pose (no overlay).
    Screenshot(PathBuf),
    /// Saves the world as a level file starting at the current camera.
    Save(PathBuf),
    /// Moves, turns or scales the instance called (or numbered) `name`.
    Set {
        name: String,
        placement: Placement,
    },
    /// Links two portals (names or indices).
    Link {
        a: String,
        b: String,
        mapping: LinkMapping,
    },
    /// Shoots portal 1 or 2 from the camera centre.
    Place(world::PortalColour),
    /// Throws a ball along the view.
    Throw,
    /// Draws the frames from now on with this renderer.
    Renderer(raster::RendererKind),
    Quit,
}

/// A command and where the script gives it.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    pub command: Command,
    pub line: usize,
    /// 1-based columns of the command's name, then of each argument.
    pub columns: Vec<usize>,
}

/// A parsed script file.
#[derive(Clone, Debug)]
pub struct Script {
    pub file: PathBuf,
    pub steps: Vec<Step>,
}

impl Script {
    /// The error for `step`'s token `token` (0: the command's name, then
    /// its arguments from 1).
    pub fn error(&self, step: &Step, token: usize, message: String) -> ScriptError {
        ScriptError {
            file: self.file.clone(),
            line: step.line,
            column: step.columns.get(token).copied().unwrap_or(1),
            message,
        }
    }

    /// The commands in order, for the runner.
    pub fn commands(&self) -> Vec<Command> {
        self.steps.iter().map(|s| s.command.clone()).collect()
    }
}

/// A script that does not parse: where and why.
#[derive(Debug)]
pub struct ScriptError {
    pub file: PathBuf,
    pub line: usize,
    /// 1-based column of the offending token.
    pub column: usize,
    pub message: String,
}

impl fmt::Display for ScriptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (file, line, column) = (self.file.display(), self.line, self.column);
        write!(f, "{file}:{line}:{column}: {}", self.message)
    }
}

impl std::error::Error for ScriptError {}

/// Every command a script may use: its name, its least and most argument
/// counts and its usage. The parser, its error messages, `play --help`
/// and docs/cli.md (checked by a test) all read this table.
pub const COMMANDS: [(&str, usize, usize, &str); 12] = [
    ("turn", 2, 2, "turn YAW PITCH"),
    ("move", 3, 3, "move F R U"),
    ("wait", 1, 1, "wait N"),
    ("pose", 0, 0, "pose"),
    ("screenshot", 1, 1, "screenshot PATH"),
    ("save", 1, 1, "save PATH"),
    ("set", 10, 10, "set NAME px py pz rx ry rz sx sy sz"),
    ("link", 2, 3, "link A B [doorway|window|rx,ry,rz]"),
    ("place", 1, 1, "place 1|2"),
    ("throw", 0, 0, "throw"),
    (
        "renderer",
        1,
        1,
        "renderer rt|raster-texture|raster-stencil|hybrid",
    ),
    ("quit", 0, 0, "quit"),
];

/// The commands' usages in one line, for messages and `--help`.
pub fn usages() -> String {
    COMMANDS.map(|c| c.3).join(", ")
}
/// The most frames one `wait` may ask for.
const MAX_WAIT: u32 = 1_000_000;

/// The longest script file read (a script is a short list of commands).
const MAX_SCRIPT_BYTES: u64 = 16 << 20;

/// Reads and parses a script file (a regular file only: a FIFO would block).
pub fn load(path: &Path) -> anyhow::Result<Script> {
    let shown = path.display();
    let cannot = |e: &dyn fmt::Display| anyhow::anyhow!("cannot read the script {shown}: {e}");
    scene::files::regular_or_absent(path).map_err(|e| cannot(&e))?;
    let size = std::fs::metadata(path).map_err(|e| cannot(&e))?.len();
    if size > MAX_SCRIPT_BYTES {
        return Err(cannot(&format!(
            "larger than {MAX_SCRIPT_BYTES} bytes: expected a script (short text)"
        )));
    }
    let text = std::fs::read_to_string(path).map_err(|e| cannot(&e))?;
    Ok(Script {
        file: path.to_path_buf(),
        steps: parse_steps(&text, path)?,
    })
}

/// A script's text, as [`load`] reads a file's (a page's scripts come as
/// text); `file` names it in errors.
pub fn from_text(text: &str, file: &Path) -> anyhow::Result<Script> {
    if text.len() as u64 > MAX_SCRIPT_BYTES {
        anyhow::bail!(
            "cannot read the script {}: larger than {MAX_SCRIPT_BYTES} bytes: expected a script (short text)",
            file.display()
        );
    }
    Ok(Script {
        file: file.to_path_buf(),
        steps: parse_steps(text, file)?,
    })
}

/// Parses a script: one command a line; blank lines and `#` comments are skipped.
pub fn parse(text: &str, file: &Path) -> Result<Vec<Command>, ScriptError> {
    Ok(parse_steps(text, file)?
        .into_iter()
        .map(|s| s.command)
        .collect())
}

/// [`parse`], keeping where each command is. A UTF-8 byte-order mark at
/// the start is skipped, as levels skip it.
pub fn parse_steps(text: &str, file: &Path) -> Result<Vec<Step>, ScriptError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut commands = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let content = raw.split('#').next().unwrap_or("");
        let tokens = tokens(content);
        let Some(&(name_column, name)) = tokens.first() else {
            continue;
        };
        let error = |column: usize, message: String| ScriptError {
            file: file.to_path_buf(),
            line: index + 1,
            column,
            message,
        };
        let args = &tokens[1..];
        let Some(&(_, least, most, _)) = COMMANDS.iter().find(|c| c.0 == name) else {
            let message = format!("unknown command {name:?}; expected one of {}", usages());
            return Err(error(name_column, message));
        };
        if !(least..=most).contains(&args.len()) {
            let column = args.get(most).map_or(name_column, |a| a.0);
            let want = match least == most {
                true => least.to_string(),
                false => format!("{least} to {most}"),
            };
            let message = format!("{name} takes {want} argument(s), found {}", args.len());
            return Err(error(column, message));
        }
        commands.push(Step {
            command: command(name, args).map_err(|(c, m)| error(c, m))?,
            line: index + 1,
            columns: tokens.iter().map(|t| t.0).collect(),
        });
    }
    Ok(commands)
}

/// Whitespace-separated tokens with their 1-based columns.
fn tokens(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in line.char_indices().chain([(line.len(), ' ')]) {
        match (c.is_whitespace(), start) {
            (false, None) => start = Some(i),
            (true, Some(s)) => {
                out.push((line[..s].chars().count() + 1, &line[s..i]));
                start = None;
            }
            _ => {}
        }
    }
    out
}

/// One command from its checked-count arguments; errors carry a column.
fn command(name: &str, args: &[(usize, &str)]) -> Result<Command, (usize, String)> {
    // Every number obeys the coordinate rule `--move` and the level do.
    let number = |i: usize, what: &str| -> Result<f64, (usize, String)> {
        let (column, token) = args[i];
        match token.parse::<f64>() {
            Ok(v) if scene::limits::coordinate_ok(v) => Ok(v),
            _ => {
                let max = scene::limits::MAX_COORD;
                let expected = format!("a finite number for {what} between -{max:e} and {max:e}");
                Err((column, format!("expected {expected}, found {token:?}")))
            }
        }
    };
    Ok(match name {
        "turn" => Command::Turn {
            yaw: number(0, "yaw (degrees)")?,
            pitch: number(1, "pitch (degrees)")?,
        },
        "move" => Command::Move {
            forward: number(0, "forward")?,
            right: number(1, "right")?,
            up: number(2, "up")?,
        },
        "wait" => {
            let (column, token) = args[0];
            match token.parse::<u32>() {
                Ok(n) if n <= MAX_WAIT => Command::Wait(n),
                _ => {
                    let message = format!("expected frames from 0 to {MAX_WAIT}, found {token:?}");
                    return Err((column, message));
                }
            }
        }
        "set" => {
            let numbers: Vec<f64> = (1..10)
                .map(|i| number(i, scene::level::TRANSFORM_FIELDS[i - 1]))
                .collect::<Result<_, _>>()?;
            let triple = |k: usize| [numbers[k], numbers[k + 1], numbers[k + 2]];
            Command::Set {
                name: args[0].1.to_string(),
                placement: Placement {
                    position: triple(0),
                    rotation_deg: triple(3),
                    scale: triple(6),
                },
            }
        }
        "link" => Command::Link {
            a: args[0].1.to_string(),
            b: args[1].1.to_string(),
            mapping: match args.get(2) {
                Some(&(column, token)) => mapping(token).ok_or_else(|| {
                    let expected = "doorway, window or rx,ry,rz (finite degrees)";
                    (column, format!("expected {expected}, found {token:?}"))
                })?,
                None => LinkMapping::Doorway,
            },
        },
        "place" => {
            let (column, token) = args[0];
            let colour = token
                .parse()
                .ok()
                .and_then(world::PortalColour::from_number);
            Command::Place(
                colour.ok_or_else(|| (column, format!("expected 1 or 2, found {token:?}")))?,
            )
        }
        "throw" => Command::Throw,
        "renderer" => {
            Command::Renderer(raster::RendererKind::parse(args[0].1).map_err(|e| (args[0].0, e))?)
        }
        "screenshot" => Command::Screenshot(PathBuf::from(args[0].1)),
        "save" => Command::Save(PathBuf::from(args[0].1)),
        "pose" => Command::Pose,
        _ => Command::Quit,
    })
}

/// `doorway`, `window` or `rx,ry,rz` (Unity Euler degrees).
fn mapping(token: &str) -> Option<LinkMapping> {
    match token {
        "doorway" => return Some(LinkMapping::Doorway),
        "window" => return Some(LinkMapping::Window),
        _ => {}
    }
    let parts: Vec<f64> = token
        .split(',')
        .map(|p| p.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect::<Option<_>>()?;
    let [x, y, z] = parts[..] else { return None };
    Some(LinkMapping::Euler([x, y, z]))
}

#[cfg(test)]
mod tests;
