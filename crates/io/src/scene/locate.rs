//! A small RON key locator: maps a key path such as `particles[0].diameter` to the
//! line and column of that key in the source text, so that physical checks done after
//! parsing can point at the file.
//!
//! The text is tokenised just enough to skip comments (`//`, nested `/* */`), strings
//! (`"…"`, raw `r#"…"#`) and chars, while a stack of open groups (`(`, `[`, `{`) tracks
//! the current struct key or list index. A group opened right after an identifier that
//! holds no keys (a newtype variant such as `Count(5)` or `Some(x)`) is transparent: its
//! single element has the path of the group itself, as in serde's paths.

use std::collections::HashMap;

/// One segment of a key path.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Seg {
    Key(String),
    Index(usize),
}

struct Frame {
    /// Path of the group itself.
    path: Vec<Seg>,
    /// Whether the group was opened right after an identifier (`Name(`).
    named: bool,
    /// Whether a `key:` was seen in the group (a struct).
    keyed: bool,
    /// The key whose value is being read, in a struct.
    key: Option<String>,
    /// Positional element number (tuples, lists).
    index: usize,
    /// Whether the current element has started.
    element_started: bool,
}

/// Positions of every key and list element of a RON text.
pub(crate) struct KeyLocator {
    positions: HashMap<Vec<Seg>, (usize, usize)>,
}

impl KeyLocator {
    /// Scans `text`. Never fails: malformed text yields fewer positions.
    pub(crate) fn new(text: &str) -> KeyLocator {
        let chars: Vec<char> = text.chars().collect();
        let mut positions = HashMap::new();
        let mut stack: Vec<Frame> = Vec::new();
        let (mut i, mut line, mut col) = (0usize, 1usize, 1usize);
        // Identifier just read and its position, waiting to see whether `:` or `(` follows.
        let mut pending: Option<(String, usize, usize)> = None;
        fn advance(chars: &[char], i: &mut usize, line: &mut usize, col: &mut usize) {
            if chars.get(*i) == Some(&'\n') {
                *line += 1;
                *col = 1;
            } else {
                *col += 1;
            }
            *i += 1;
        }
        // Element start in the innermost frame: records its index position.
        fn start_element(
            stack: &mut [Frame],
            positions: &mut HashMap<Vec<Seg>, (usize, usize)>,
            at: (usize, usize),
        ) {
            if let Some(top) = stack.last_mut() {
                if !top.element_started {
                    top.element_started = true;
                    if top.key.is_none() {
                        let mut p = top.path.clone();
                        if !top.named || top.keyed {
                            p.push(Seg::Index(top.index));
                        }
                        positions.entry(p).or_insert(at);
                    }
                }
            }
        }
        fn value_path(stack: &[Frame]) -> Vec<Seg> {
            match stack.last() {
                None => Vec::new(),
                Some(top) => {
                    let mut p = top.path.clone();
                    if let Some(k) = &top.key {
                        p.push(Seg::Key(k.clone()));
                    } else if !top.named || top.keyed {
                        p.push(Seg::Index(top.index));
                    }
                    p
                }
            }
        }
        while i < chars.len() {
            let c = chars[i];
            // Comments.
            if c == '/' && chars.get(i + 1) == Some(&'/') {
                while i < chars.len() && chars[i] != '\n' {
                    advance(&chars, &mut i, &mut line, &mut col);
                }
                continue;
            }
            if c == '/' && chars.get(i + 1) == Some(&'*') {
                let mut depth = 0usize;
                while i < chars.len() {
                    if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                        depth += 1;
                        advance(&chars, &mut i, &mut line, &mut col);
                        advance(&chars, &mut i, &mut line, &mut col);
                    } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                        depth = depth.saturating_sub(1);
                        advance(&chars, &mut i, &mut line, &mut col);
                        advance(&chars, &mut i, &mut line, &mut col);
                        if depth == 0 {
                            break;
                        }
                    } else {
                        advance(&chars, &mut i, &mut line, &mut col);
                    }
                }
                continue;
            }
            if c.is_whitespace() {
                advance(&chars, &mut i, &mut line, &mut col);
                continue;
            }
            let at = (line, col);
            if c.is_alphabetic() || c == '_' {
                // Raw string r"…" / r#"…"#.
                if c == 'r' && matches!(chars.get(i + 1), Some('"') | Some('#')) {
                    let mut j = i + 1;
                    let mut hashes = 0;
                    while chars.get(j) == Some(&'#') {
                        hashes += 1;
                        j += 1;
                    }
                    if chars.get(j) == Some(&'"') {
                        start_element(&mut stack, &mut positions, at);
                        pending = None;
                        while i <= j {
                            advance(&chars, &mut i, &mut line, &mut col);
                        }
                        while i < chars.len() {
                            if chars[i] == '"'
                                && (1..=hashes).all(|h| chars.get(i + h) == Some(&'#'))
                            {
                                for _ in 0..=hashes {
                                    advance(&chars, &mut i, &mut line, &mut col);
                                }
                                break;
                            }
                            advance(&chars, &mut i, &mut line, &mut col);
                        }
                        continue;
                    }
                }
                let mut word = String::new();
                while i < chars.len()
                    && (chars[i].is_alphanumeric() || chars[i] == '_' || chars[i] == '#')
                {
                    word.push(chars[i]);
                    advance(&chars, &mut i, &mut line, &mut col);
                }
                pending = Some((word, at.0, at.1));
                continue;
            }
            match c {
                ':' => {
                    if let (Some((word, l, cc)), Some(top)) = (pending.take(), stack.last_mut()) {
                        top.keyed = true;
                        top.key = Some(word.clone());
                        top.element_started = true;
                        let mut p = top.path.clone();
                        p.push(Seg::Key(word));
                        positions.entry(p).or_insert((l, cc));
                    }
                }
                '(' | '[' | '{' => {
                    let named = c == '(' && pending.is_some();
                    let at_elem = match &pending {
                        Some((_, l, cc)) => (*l, *cc),
                        None => at,
                    };
                    pending = None;
                    start_element(&mut stack, &mut positions, at_elem);
                    let path = value_path(&stack);
                    stack.push(Frame {
                        path,
                        named,
                        keyed: false,
                        key: None,
                        index: 0,
                        element_started: false,
                    });
                }
                ')' | ']' | '}' => {
                    if pending.take().is_some() {
                        // An identifier value such as `NoSlipWall` ending the group.
                    }
                    stack.pop();
                }
                ',' => {
                    if let Some((_, l, cc)) = pending.take() {
                        start_element(&mut stack, &mut positions, (l, cc));
                    }
                    if let Some(top) = stack.last_mut() {
                        if top.key.take().is_none() {
                            top.index += 1;
                        }
                        top.element_started = false;
                    }
                }
                '"' | '\'' => {
                    if let Some((_, l, cc)) = pending.take() {
                        start_element(&mut stack, &mut positions, (l, cc));
                    }
                    start_element(&mut stack, &mut positions, at);
                    let quote = c;
                    advance(&chars, &mut i, &mut line, &mut col);
                    while i < chars.len() && chars[i] != quote {
                        if chars[i] == '\\' {
                            advance(&chars, &mut i, &mut line, &mut col);
                        }
                        if i < chars.len() {
                            advance(&chars, &mut i, &mut line, &mut col);
                        }
                    }
                }
                _ => {
                    if let Some((_, l, cc)) = pending.take() {
                        start_element(&mut stack, &mut positions, (l, cc));
                    }
                    start_element(&mut stack, &mut positions, at);
                }
            }
            if i < chars.len() {
                advance(&chars, &mut i, &mut line, &mut col);
            }
        }
        KeyLocator { positions }
    }

    /// Line and column of the key path `path` (as written in messages: `a.b[2].c`),
    /// or of its longest located prefix. Segments that start with an upper-case
    /// letter (enum variants) are skipped. `None` when nothing matches.
    pub(crate) fn locate(&self, path: &str) -> Option<(usize, usize)> {
        let mut segs = parse_path(path);
        loop {
            if let Some(&p) = self.positions.get(&segs) {
                return Some(p);
            }
            segs.pop()?;
        }
    }
}

fn parse_path(path: &str) -> Vec<Seg> {
    let mut segs = Vec::new();
    for part in path.split('.') {
        let mut rest = part;
        if let Some(b) = rest.find('[') {
            let name = &rest[..b];
            if !name.is_empty() && !name.starts_with(|c: char| c.is_uppercase()) {
                segs.push(Seg::Key(name.to_string()));
            }
            rest = &rest[b..];
            while let Some(stripped) = rest.strip_prefix('[') {
                let end = stripped.find(']').unwrap_or(stripped.len());
                if let Ok(n) = stripped[..end].parse() {
                    segs.push(Seg::Index(n));
                }
                rest = stripped.get(end + 1..).unwrap_or("");
            }
        } else if !rest.is_empty() && !rest.starts_with(|c: char| c.is_uppercase()) {
            segs.push(Seg::Key(rest.to_string()));
        }
    }
    segs
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"// a comment with (brackets: [
(
    fluids: (
        liquid: (density: 998.2, /* (x: 1) */ viscosity: 1e-3),
        name: "a(b: c]",
    ),
    particles: [
        Insert(
            material: "glass",
            amount: Count(5),
        ),
        List(
            material: "glass",
            particles: [(position: (1.0, 2.0, 3.0), diameter: 2e-3)],
        ),
    ],
    gravity: Some((0.0, 0.0, -9.81)),
)
"#;

    /// Line and column of the `nth` occurrence of `needle` on line `line`.
    fn at(line: usize, needle: &str, nth: usize) -> Option<(usize, usize)> {
        let l = TEXT.lines().nth(line - 1).unwrap();
        let byte = l.match_indices(needle).nth(nth).unwrap().0;
        Some((line, l[..byte].chars().count() + 1))
    }

    #[test]
    fn finds_keys_elements_and_prefixes() {
        let k = KeyLocator::new(TEXT);
        assert_eq!(k.locate("fluids"), at(3, "fluids", 0));
        assert_eq!(k.locate("fluids.liquid.density"), at(4, "density", 0));
        assert_eq!(k.locate("fluids.liquid.viscosity"), at(4, "viscosity", 0));
        assert_eq!(k.locate("fluids.name"), at(5, "name", 0));
        assert_eq!(k.locate("particles[0]"), at(8, "Insert", 0));
        assert_eq!(k.locate("particles[0].Insert.amount"), at(10, "amount", 0));
        assert_eq!(k.locate("particles[1].material"), at(13, "material", 0));
        assert_eq!(
            k.locate("particles[1].particles[0].diameter"),
            at(14, "diameter", 0)
        );
        assert_eq!(
            k.locate("particles[1].particles[0].position[2]"),
            at(14, "3.0", 0)
        );
        assert_eq!(k.locate("gravity[2]"), at(17, "-9.81", 0));
        // Unknown tail: the longest known prefix.
        assert_eq!(k.locate("fluids.liquid.nothing"), at(4, "liquid", 0));
        assert_eq!(k.locate("nothing"), None);
    }
}
