//! The mutations of the fuzzer: byte flips, token deletion and duplication, numbers
//! replaced by extremes, truncation, deep nesting and splices, applied to a seed's
//! bytes by a small deterministic generator (so that a run is repeated by its seed).

/// SplitMix64 (Steele, Lea & Flood 2014, OOPSLA): a fast 64-bit generator whose
/// streams are reproducible from one seed.
pub struct Rng(u64);

impl Rng {
    /// The generator of `seed`.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A uniform integer in `0..n` (`n` > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    /// One element of `items`.
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Numbers that break readers: not a number, infinities, negative zero, the edges of
/// f64, u32 and u64, and spellings a parser may or may not take.
pub const EXTREMES: [&str; 18] = [
    "NaN",
    "inf",
    "-inf",
    "-0.0",
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-308",
    "5e-324",
    "1e999",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "18446744073709551615",
    "18446744073709551616",
    "0x7fffffff",
    "1_000",
];

/// The tokens of `text` as byte ranges: runs of letters, digits and `._+-`, or single
/// other bytes (punctuation, white space).
fn tokens(text: &[u8]) -> Vec<(usize, usize)> {
    let word = |b: u8| b.is_ascii_alphanumeric() || matches!(b, b'.' | b'_' | b'+' | b'-');
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let start = i;
        if word(text[i]) {
            while i < text.len() && word(text[i]) {
                i += 1;
            }
        } else {
            i += 1;
        }
        out.push((start, i));
    }
    out
}

/// Whether a token is a number (starts with a digit, or a sign and a digit).
fn is_number(t: &[u8]) -> bool {
    let t = t.strip_prefix(b"-").unwrap_or(t);
    t.first().is_some_and(u8::is_ascii_digit)
}

/// `input` with one mutation applied, chosen by `rng`; `other` is a second seed to
/// splice from.
pub fn mutate_once(rng: &mut Rng, input: &[u8], other: &[u8]) -> Vec<u8> {
    let mut v = input.to_vec();
    if v.is_empty() {
        v.extend_from_slice(other);
        return v;
    }
    let toks = tokens(&v);
    let (s, e) = *rng.pick(&toks);
    match rng.below(9) {
        0 => {
            let i = rng.below(v.len());
            v[i] ^= 1 << rng.below(8);
        }
        1 => {
            v.drain(s..e);
        }
        2 => {
            let t = v[s..e].to_vec();
            let times = if rng.below(4) == 0 {
                1 + rng.below(1000)
            } else {
                1
            };
            for _ in 0..times {
                v.splice(s..s, t.iter().copied());
            }
        }
        3 => {
            // A number (or, where the text has none here, any token) by an extreme.
            let at = toks
                .iter()
                .filter(|(a, b)| is_number(&v[*a..*b]))
                .copied()
                .collect::<Vec<_>>();
            let (a, b) = if at.is_empty() {
                (s, e)
            } else {
                *rng.pick(&at)
            };
            v.splice(a..b, rng.pick(&EXTREMES).bytes());
        }
        4 => v.truncate(rng.below(v.len())),
        5 => {
            // Deep nesting around a token.
            let deepest = if rng.below(2) == 0 { 8 } else { 5000 };
            let depth = 1 + rng.below(deepest);
            let (open, close) = *rng.pick(&[("(", ")"), ("[", "]"), ("Gas(", ")"), ("Some(", ")")]);
            let mut n = open.repeat(depth).into_bytes();
            n.extend_from_slice(&v[s..e]);
            n.extend(close.repeat(depth).bytes());
            v.splice(s..e, n);
        }
        6 => {
            // A chunk of the other seed spliced in.
            if !other.is_empty() {
                let a = rng.below(other.len());
                let b = (a + 1 + rng.below(200)).min(other.len());
                v.splice(s..s, other[a..b].iter().copied());
            }
        }
        7 => {
            let i = rng.below(v.len() + 1);
            let b = *rng.pick(&[
                0u8, b'\n', b'\r', b',', b'"', 0xef, 0xbb, 0xbf, 0xff, b'/', b'*',
            ]);
            v.insert(i, b);
        }
        _ => {
            // An 8-byte word (a binary length or value) by an extreme.
            if v.len() >= 8 {
                let i = rng.below(v.len() - 7);
                let w: u64 = *rng.pick(&[
                    0,
                    1,
                    u64::MAX,
                    u64::MAX / 8,
                    u32::MAX as u64,
                    f64::NAN.to_bits(),
                    f64::INFINITY.to_bits(),
                    (-0.0f64).to_bits(),
                    1 << 40,
                ]);
                v[i..i + 8].copy_from_slice(&w.to_le_bytes());
            }
        }
    }
    v
}

/// `input` with one to four mutations.
pub fn mutate(rng: &mut Rng, input: &[u8], other: &[u8]) -> Vec<u8> {
    let mut v = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        v = mutate_once(rng, &v, other);
    }
    v
}
