//! The page's side of the window: what the page's script calls
//! ([`start`], [`offer`], [`models_named`]) and the host that hands the
//! window the levels the page offers and the page the window's news.
//!
//! News reaches the page as `news(kind, json)` calls on the function it
//! gave [`start`]: `started` `{level, tracer}`, `presented` `{frames,
//! pose, renderer}`, `level` `{level}` (a level offered is shown now),
//! `pose` (a script's `pose` command, the pose itself),
//! `refused` `{message}` (a level that did not load; the last good one
//! stays) and `failed` `{message}` (the window stopped).

use std::cell::RefCell;
use std::collections::VecDeque;
use std::path::PathBuf;
use std::rc::Rc;

use play::{Host, News, Offered, PlayOptions};
use scene::level::ModelSource;
use serde_json::{Value, json};
use wasm_bindgen::prelude::*;
use world::World;

use crate::files::{self, Files};

type Inbox = Rc<RefCell<VecDeque<Result<Offered, String>>>>;

thread_local! {
    /// The running window's inbox, where [`offer`] leaves levels.
    static INBOX: RefCell<Option<Inbox>> = const { RefCell::new(None) };
}

/// Starts the window on `canvas` with the level `level`, one of `files`
/// (a `Map` of names to `Uint8Array`s). `options` is a JSON object (see
/// [`options`]); `news` is called with what happens. A level that does
/// not load is an error here, with its `file:line:col`.
#[wasm_bindgen]
pub fn start(
    canvas: web_sys::HtmlCanvasElement,
    level: String,
    files: js_sys::Map,
    options: &str,
    news: js_sys::Function,
) -> Result<(), JsError> {
    install_panic_news(news.clone());
    let files = files_of(&files)?;
    let opened = files.level(&level).map_err(|e| JsError::new(&e))?;
    let options: Value =
        serde_json::from_str(options).map_err(|e| JsError::new(&format!("options: {e}")))?;
    let opts = play_options(&level, &options).map_err(|e| JsError::new(&format!("{e:#}")))?;
    let inbox = Inbox::default();
    INBOX.with(|i| *i.borrow_mut() = Some(inbox.clone()));
    let host = PageHost {
        inbox,
        news,
        gun: files::gun_models(),
    };
    play::run_in_browser(opts, World::new(opened), Box::new(host), canvas)
        .map_err(|e| JsError::new(&format!("{e:#}")))
}

/// Offers the running window another level, `level` among `files`. A
/// level that does not load is an error (with its `file:line:col`), and
/// the window keeps the level it shows.
#[wasm_bindgen]
pub fn offer(level: String, files: js_sys::Map) -> Result<(), JsError> {
    let files = files_of(&files)?;
    let opened = files.level(&level).map_err(|e| JsError::new(&e))?;
    INBOX.with(|i| match i.borrow().as_ref() {
        Some(inbox) => {
            inbox
                .borrow_mut()
                .push_back(Ok(Offered::Opened(World::new(opened))));
            Ok(())
        }
        None => Err(JsError::new("the window has not started")),
    })
}

/// The models the text level `file` (its bytes `text`) names, for the
/// page to fetch before offering it.
#[wasm_bindgen]
pub fn models_named(text: &[u8], file: &str) -> Vec<String> {
    files::models_named(text, file)
}

/// Where a shipped level's model may be, in the order tried.
#[wasm_bindgen]
pub fn model_file_names(name: &str) -> Vec<String> {
    files::model_file_names(name).to_vec()
}

/// The page's options: `width`, `height` (the canvas, pixels), `scale`
/// (a fixed traced fraction, else dynamic resolution), `samples` (what
/// the still image refines to), `max_hops`, `renderer`, `tracer` (`cpu`
/// or `gpu`, the default here: the page exists to show the kernel),
/// `hud` (false hides it until F1) and `script` (a play script's text,
/// replayed one command a frame).
fn play_options(level: &str, options: &Value) -> anyhow::Result<PlayOptions> {
    let uint = |key: &str, default: u32| -> anyhow::Result<u32> {
        match options.get(key) {
            None | Some(Value::Null) => Ok(default),
            Some(v) => v
                .as_u64()
                .and_then(|n| u32::try_from(n).ok())
                .ok_or_else(|| anyhow::anyhow!("{key}: expected a whole number, found {v}")),
        }
    };
    let width = uint("width", 1280)?;
    let height = uint("height", 720)?;
    let settings = trace::RenderSettings {
        width,
        height,
        ..Default::default()
    };
    trace::limits::check(&settings, (width, height))?;
    let script = match options.get("script").and_then(Value::as_str) {
        Some(text) => Some(play::script::from_text(
            text,
            std::path::Path::new("script"),
        )?),
        None => None,
    };
    let scale = match options.get("scale") {
        None | Some(Value::Null) => None,
        Some(v) => Some(
            v.as_f64()
                .filter(|s| *s > 0.0 && *s <= 1.0)
                .ok_or_else(|| {
                    anyhow::anyhow!("scale: expected a fraction above 0 and at most 1, found {v}")
                })? as f32,
        ),
    };
    let scripted = script.is_some();
    let renderer = match options.get("renderer").and_then(Value::as_str) {
        Some(name) => {
            raster::RendererKind::parse(name).map_err(|e| anyhow::anyhow!("renderer: {e}"))?
        }
        None => raster::RendererKind::RayTraced,
    };
    let cpu = match options.get("tracer").and_then(Value::as_str) {
        None | Some("gpu") => false,
        Some("cpu") => true,
        Some(other) => anyhow::bail!("tracer: expected cpu or gpu, found {other:?}"),
    };
    let samples = match options.get("samples") {
        None | Some(Value::Null) => None,
        Some(v) => match uint("samples", 1)? {
            n if trace::limits::samples_ok(n) => Some(n),
            _ => anyhow::bail!(
                "samples: expected {}, found {v}",
                trace::limits::samples_rule()
            ),
        },
    };
    let max_hops = match uint("max_hops", trace::RenderSettings::default().max_hops)? {
        n if trace::limits::hops_ok(n) => n,
        n => anyhow::bail!(
            "max_hops: expected {}, found {n}",
            trace::limits::hops_rule()
        ),
    };
    Ok(PlayOptions {
        level: PathBuf::from(level),
        width,
        height,
        frames: None,
        screenshot: None,
        backend: None,
        max_hops,
        resolution: play::dynres::resolution(scale, None, scripted),
        max_samples: play::progressive::max_samples(samples, scripted),
        script,
        renderer,
        forced: (cpu, !cpu),
        hud: options.get("hud").and_then(Value::as_bool).unwrap_or(true),
    })
}

/// The files of a `Map` of names to `Uint8Array`s.
fn files_of(map: &js_sys::Map) -> Result<Files, JsError> {
    let mut files = Files::new();
    let mut bad = None;
    map.for_each(
        &mut |value, key| match (key.as_string(), value.dyn_into::<js_sys::Uint8Array>()) {
            (Some(name), Ok(bytes)) => files.insert(name, bytes.to_vec()),
            (name, _) => bad = Some(name.unwrap_or_default()),
        },
    );
    match bad {
        Some(name) => Err(JsError::new(&format!(
            "file {name:?}: expected a name and its bytes (a Uint8Array)"
        ))),
        None => Ok(files),
    }
}

/// A panic becomes the page's `failed` news, not only a console line.
fn install_panic_news(news: js_sys::Function) {
    std::panic::set_hook(Box::new(move |info| {
        let message = format!("raygate stopped: {info}");
        web_sys::console::error_1(&message.clone().into());
        tell(&news, "failed", &json!({ "message": message }));
    }));
}

fn tell(news: &js_sys::Function, kind: &str, payload: &Value) {
    let _ = news.call2(&JsValue::NULL, &kind.into(), &payload.to_string().into());
}

struct PageHost {
    inbox: Inbox,
    news: js_sys::Function,
    gun: Files,
}

impl Host for PageHost {
    fn poll_level(&mut self) -> Option<Result<Offered, String>> {
        self.inbox.borrow_mut().pop_front()
    }

    fn gun_models(&mut self) -> Box<dyn ModelSource + '_> {
        Box::new(files::model_source(&self.gun))
    }

    fn tell(&mut self, news: News<'_>) {
        let (kind, payload) = match news {
            News::Started { level, tracer } => {
                ("started", json!({ "level": level, "tracer": tracer }))
            }
            News::Presented {
                frames,
                pose,
                renderer,
            } => (
                "presented",
                json!({
                    "frames": frames,
                    "pose": play::pose::pose_json(pose),
                    "renderer": renderer,
                }),
            ),
            News::Took { level } => ("level", json!({ "level": level })),
            News::Pose(pose) => ("pose", pose.clone()),
            News::LevelRefused(message) => ("refused", json!({ "message": message })),
            News::Failed(message) => ("failed", json!({ "message": message })),
        };
        tell(&self.news, kind, &payload);
    }
}
