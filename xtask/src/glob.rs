//! A minimal glob matcher for `--case` patterns: `*` matches any run of characters
//! (including `/`), `?` one character; everything else matches itself.

/// Whether `name` matches `pattern`.
pub fn matches(pattern: &str, name: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let s: Vec<char> = name.chars().collect();
    // Iterative matcher with backtracking to the last `*`.
    let (mut pi, mut si) = (0usize, 0usize);
    let mut star: Option<(usize, usize)> = None;
    while si < s.len() {
        if pi < p.len() && (p[pi] == '?' || p[pi] == s[si]) {
            pi += 1;
            si += 1;
        } else if pi < p.len() && p[pi] == '*' {
            star = Some((pi, si));
            pi += 1;
        } else if let Some((sp, ss)) = star {
            pi = sp + 1;
            si = ss + 1;
            star = Some((sp, ss + 1));
        } else {
            return false;
        }
    }
    while pi < p.len() && p[pi] == '*' {
        pi += 1;
    }
    pi == p.len()
}

#[cfg(test)]
mod tests {
    use super::matches;

    #[test]
    fn star_and_question_mark() {
        assert!(matches("mesh/*", "mesh/laplacian-order"));
        assert!(matches("*order", "mesh/laplacian-order"));
        assert!(matches("mesh/laplacian-order", "mesh/laplacian-order"));
        assert!(matches("m?sh/*", "mesh/x"));
        assert!(!matches("dem/*", "mesh/laplacian-order"));
        assert!(!matches("mesh", "mesh/laplacian-order"));
        assert!(matches("*", ""));
        assert!(!matches("?", ""));
    }
}
