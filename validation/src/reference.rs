//! The one reader of the reference tables in `validation/*.csv`.
//!
//! Every table is plain comma-separated text: lines starting with `#` (the source, the
//! formula, the conditions) and blank lines are skipped, the first other line is the
//! header naming the columns, and every following line is a row with as many fields as
//! the header. Fields are trimmed; numbers are read with Rust's `f64` parser (which
//! accepts `1e-3`, `6.511E-02` and `NaN`), so the same text always gives the same bits.

/// A parsed reference table: the header's column names and the rows' fields.
pub(crate) struct Table {
    file: &'static str,
    header: Vec<&'static str>,
    rows: Vec<Vec<&'static str>>,
}

impl Table {
    /// Parses `text`, the contents of `validation/{file}` (embedded with
    /// `include_str!`); an error names the file and the line that does not fit the
    /// header.
    pub(crate) fn parse(file: &'static str, text: &'static str) -> Result<Table, String> {
        let mut lines = text
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty() && !l.starts_with('#'));
        let header: Vec<&str> = lines
            .next()
            .ok_or_else(|| format!("{file}: no header line"))?
            .split(',')
            .map(str::trim)
            .collect();
        let mut rows = Vec::new();
        for l in lines {
            let row: Vec<&str> = l.split(',').map(str::trim).collect();
            if row.len() != header.len() {
                return Err(format!(
                    "{file}: expected {} fields ({}) in {l}",
                    header.len(),
                    header.join(",")
                ));
            }
            rows.push(row);
        }
        Ok(Table { file, header, rows })
    }

    /// The rows, each a field per column of the header.
    pub(crate) fn rows(&self) -> &[Vec<&'static str>] {
        &self.rows
    }

    /// The first row whose first field is `key` (a case name, say).
    pub(crate) fn row(&self, key: &str) -> Result<&[&'static str], String> {
        self.rows
            .iter()
            .find(|r| r[0] == key)
            .map(Vec::as_slice)
            .ok_or_else(|| format!("{}: no row {key}", self.file))
    }

    /// Field `column` of `row` as a number.
    pub(crate) fn number(&self, row: &[&str], column: usize) -> Result<f64, String> {
        let field = row.get(column).ok_or_else(|| {
            format!(
                "{}: row {} has no column {column}",
                self.file,
                row.join(",")
            )
        })?;
        field.parse::<f64>().map_err(|err| {
            format!(
                "{}: column {} of row {}: {field}: {err}",
                self.file,
                self.header.get(column).copied().unwrap_or("?"),
                row.join(",")
            )
        })
    }

    /// Every row as numbers (a table whose fields are all numeric).
    pub(crate) fn numbers(&self) -> Result<Vec<Vec<f64>>, String> {
        self.rows
            .iter()
            .map(|r| (0..r.len()).map(|c| self.number(r, c)).collect())
            .collect()
    }

    /// Columns `x` and `y` of `row` as an (x, y) point.
    pub(crate) fn point(&self, row: &[&str], x: usize, y: usize) -> Result<(f64, f64), String> {
        Ok((self.number(row, x)?, self.number(row, y)?))
    }

    /// Columns 0 and 1 of every row as (x, y) points (a two-column table).
    pub(crate) fn points(&self) -> Result<Vec<(f64, f64)>, String> {
        self.rows.iter().map(|r| self.point(r, 0, 1)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::Table;

    #[test]
    fn comments_and_header_are_skipped_and_rows_keep_their_digits() {
        let t = Table::parse("t.csv", "# source\n\nSt,e\n5, 0.00091\n1e3,6.511E-02\n").unwrap();
        // 0.00091 and 6.511E-02 are not representable exactly: the reader must give
        // the same bits as the literal.
        assert_eq!(
            t.points().unwrap(),
            vec![(5.0, 0.00091), (1000.0, 6.511e-2)]
        );
        assert_eq!(t.row("1e3").unwrap(), ["1e3", "6.511E-02"]);
        assert!(t.row("7").unwrap_err().contains("no row 7"));
    }

    #[test]
    fn a_short_row_or_a_word_is_an_error_naming_the_file() {
        let short = Table::parse("t.csv", "a,b\n1,2\n3\n").err().unwrap();
        assert!(
            short.contains("t.csv") && short.contains("expected 2 fields"),
            "{short}"
        );
        let t = Table::parse("t.csv", "a,b\n1,x\n").unwrap();
        let word = t.numbers().unwrap_err();
        assert!(word.contains("column b") && word.contains("x"), "{word}");
    }
}
