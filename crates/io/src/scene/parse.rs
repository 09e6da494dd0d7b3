//! Parsing a scene: RON syntax and types (with serde's key path and ron's position),
//! then the physical checks of [`Scene::check`] located in the text.

use std::io::Read;
use std::path::Path;

use ron::error::{Error as RonError, SpannedError};
use ron::extensions::Extensions;
use serde_path_to_error::{Path as KeyPath, Segment};

use super::locate::KeyLocator;
use super::{Problem, Scene, SceneError};

/// The RON options of scene files: the `implicit_some` extension is on, so an optional
/// value is written bare (`capillary: 0.5`, not `capillary: Some(0.5)`).
fn options() -> ron::Options {
    ron::Options::default().with_default_extension(Extensions::IMPLICIT_SOME)
}

/// The largest scene file read (bytes): 64 MiB, about 900,000 listed particles at 70
/// bytes each; a larger set belongs in a packed bed, which has its own bound
/// ([`super::MAX_PACKED_BYTES`]).
pub const MAX_SCENE_BYTES: u64 = 64 << 20;

/// Reads and parses the scene file at `path` (UTF-8, at most [`MAX_SCENE_BYTES`], a
/// byte-order mark allowed); relative paths inside it resolve against its directory,
/// and the packed beds it names are read and checked (every centre inside the domain,
/// no overlap past [`super::PACKED_OVERLAP`]), a problem with the bed's file and line.
pub fn load_scene(path: impl AsRef<Path>) -> Result<Scene, SceneError> {
    let path = path.as_ref();
    let origin = path.display().to_string();
    let io = |source| SceneError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_SCENE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    let text = scene_text(bytes).map_err(|p| SceneError::Invalid {
        origin: origin.clone(),
        problems: vec![p],
    })?;
    let mut scene = parse_scene(&text, &origin)?;
    scene.base_dir = Some(
        path.parent()
            .map_or_else(|| Path::new(".").to_path_buf(), Path::to_path_buf),
    );
    super::files::check_files(&scene)?;
    Ok(scene)
}

/// The text of a scene file's bytes, or why they are not a scene's text: longer than
/// [`MAX_SCENE_BYTES`], UTF-16, or not UTF-8 (with the line and column of the first
/// byte that is not).
fn scene_text(bytes: Vec<u8>) -> Result<String, Problem> {
    let whole = |message: String| Problem {
        path: ".".into(),
        line: 0,
        column: 0,
        message,
    };
    if bytes.len() as u64 > MAX_SCENE_BYTES {
        return Err(whole(format!(
            "the file is longer than {MAX_SCENE_BYTES} bytes; expected a scene of at most that size (put large particle sets in a packed bed)"
        )));
    }
    if bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]) {
        return Err(whole(
            "the file starts with a UTF-16 byte-order mark; expected UTF-8 text (save it as UTF-8)"
                .into(),
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let bad = e.as_bytes()[good.len()];
        // Valid up to `good`, so its text is whole and its lines count.
        let before = std::str::from_utf8(good).unwrap_or_default();
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Problem {
            path: ".".into(),
            line,
            column,
            message: format!("byte 0x{bad:02x} is not UTF-8; expected a UTF-8 text file"),
        }
    })
}

/// Parses and checks a scene from `text`; `origin` names it in messages (a file name).
///
/// A syntax or type error stops parsing and is reported alone; otherwise every
/// physical problem is reported, each with the line:column of its key.
/// A UTF-8 byte-order mark at the start of `text` is skipped (editors on Windows write
/// one; it is not part of the RON text).
pub fn parse_scene(text: &str, origin: &str) -> Result<Scene, SceneError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let fail = |problems: Vec<Problem>| SceneError::Invalid {
        origin: origin.to_string(),
        problems,
    };
    let mut de = ron::Deserializer::from_str_with_options(text, &options())
        .map_err(|e| fail(vec![syntax_problem(text, &e, String::from("."))]))?;
    let scene = match serde_path_to_error::deserialize::<_, Scene>(&mut de) {
        Ok(s) => s,
        Err(e) => {
            let path = e.path().clone();
            let spanned = de.span_error(e.into_inner());
            return Err(fail(vec![syntax_problem(
                text,
                &spanned,
                format_path(&path),
            )]));
        }
    };
    if let Err(e) = de.end() {
        let spanned = de.span_error(e);
        return Err(fail(vec![syntax_problem(text, &spanned, ".".into())]));
    }
    let found = scene.check();
    if found.is_empty() {
        return Ok(scene);
    }
    let locator = KeyLocator::new(text);
    let mut problems: Vec<Problem> = found
        .into_iter()
        .map(|(path, message)| {
            let (line, column) = locator.locate(&path).unwrap_or((0, 0));
            Problem {
                path,
                line,
                column,
                message,
            }
        })
        .collect();
    problems.sort_by_key(|p| (p.line, p.column));
    Err(fail(problems))
}

/// A key path as written in messages (`a.b[0].c`), without enum variant names.
fn format_path(path: &KeyPath) -> String {
    let mut s = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => s.push_str(&format!("[{index}]")),
            Segment::Map { key } => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(key);
            }
            Segment::Enum { .. } | Segment::Unknown => {}
        }
    }
    if s.is_empty() { ".".into() } else { s }
}

fn join(path: &str, key: &str) -> String {
    if path == "." {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

/// Rewords ron's message and attaches the key path and position.
fn syntax_problem(text: &str, e: &SpannedError, path: String) -> Problem {
    let (line, column) = (e.span.start.line, e.span.start.col);
    if fraction_where_integer(text, line, column)
        && matches!(
            e.code,
            RonError::ExpectedComma
                | RonError::ExpectedArrayEnd
                | RonError::ExpectedStructLikeEnd
                | RonError::ExpectedInteger
        )
    {
        return Problem {
            path,
            line,
            column,
            message: "found a number with a decimal point or exponent; expected a whole number (an integer such as 10)".into(),
        };
    }
    let mut path = path;
    let message = match &e.code {
        RonError::NoSuchStructField { expected, found, .. } => {
            // serde's path ends at the struct; name the unknown key itself.
            if !path.ends_with(found.as_str()) {
                path = join(&path, found);
            }
            format!("unknown key `{found}`; expected one of the valid keys here: {}", expected.join(", "))
        }
        RonError::MissingStructField { field, .. } => {
            if !path.ends_with(field) {
                path = join(&path, field);
            }
            format!("missing key `{field}`; expected it in this section (it has no default)")
        }
        RonError::DuplicateStructField { field, .. } => {
            format!("key `{field}` is given twice; expected each key once")
        }
        RonError::NoSuchEnumVariant { expected, found, .. } => {
            format!("unknown choice `{found}`; expected one of: {}", expected.join(", "))
        }
        RonError::ExpectedInteger | RonError::IntegerOutOfBounds => {
            "expected a whole number (an integer without a decimal point or exponent, not negative for a count)".into()
        }
        RonError::InvalidValueForType { expected, found } => {
            if expected.contains("integer") || expected.starts_with('u') || expected.starts_with('i') {
                format!("found {found}; expected a whole number (an integer without a decimal point or exponent)")
            } else {
                format!("found {found}; expected {expected}")
            }
        }
        RonError::ExpectedFloat => "expected a number (m, s, kg/m³, … as documented)".into(),
        RonError::ExpectedDifferentLength { expected, found } => {
            format!("found {found} elements; expected {expected}")
        }
        RonError::ExpectedString | RonError::ExpectedStringEnd => "expected a string in double quotes".into(),
        RonError::ExpectedBoolean => "expected `true` or `false`".into(),
        RonError::Eof => "the file ends early; expected more (a closing bracket or value is missing)".into(),
        RonError::TrailingCharacters => "text after the end of the scene; expected nothing after the closing `)`".into(),
        other => other.to_string(),
    };
    Problem {
        path,
        line,
        column,
        message,
    }
}

/// Whether ron stopped at the `.`/`e` of a number whose integer part it had read as a
/// whole number: ron then says "Expected comma", which misleads.
fn fraction_where_integer(text: &str, line: usize, column: usize) -> bool {
    let Some(l) = text.lines().nth(line.wrapping_sub(1)) else {
        return false;
    };
    let chars: Vec<char> = l.chars().collect();
    let at = column.wrapping_sub(1);
    matches!(chars.get(at), Some('.' | 'e' | 'E'))
        && at > 0
        && chars[at - 1].is_ascii_digit()
        && chars
            .get(at + 1)
            .is_some_and(|c| c.is_ascii_digit() || *c == '-' || *c == '+')
}
