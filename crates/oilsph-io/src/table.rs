//! Small CSV tables: `diagnostics.csv` of a run and the reference data files.
//!
//! The format is plain comma-separated values: lines starting with `#` (after optional
//! blanks) and blank lines are skipped, the first other line is the header, every later line
//! a row with one field per column. No quoting (none of our files needs it).

use anyhow::{anyhow, bail, Context as _};
use std::path::Path;

/// A CSV file as text cells: its header and rows.
#[derive(Clone, Debug, PartialEq)]
pub struct Records {
    /// Column names, in order.
    pub columns: Vec<String>,
    /// Rows, one cell per column.
    pub rows: Vec<Vec<String>>,
}

/// A numeric table: column names and rows of numbers (an empty cell is NaN).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Column names, in order.
    pub columns: Vec<String>,
    /// Rows, one value per column.
    pub rows: Vec<Vec<f64>>,
}

/// Parses CSV text; `source` names it in errors (a file name).
pub fn parse_records(text: &str, source: &str) -> anyhow::Result<Records> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((_, header)) = lines.next() else {
        bail!("{source}: no header line (the file is empty or only comments)");
    };
    let columns: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
    if let Some(dup) = columns
        .iter()
        .enumerate()
        .find(|(k, c)| columns[..*k].contains(c))
    {
        bail!("{source}: column `{}` appears twice in the header", dup.1);
    }
    let mut rows = Vec::new();
    for (no, line) in lines {
        let cells: Vec<String> = line.split(',').map(|c| c.trim().to_string()).collect();
        if cells.len() != columns.len() {
            bail!(
                "{source}:{no}: {} fields, the header has {} columns",
                cells.len(),
                columns.len()
            );
        }
        rows.push(cells);
    }
    Ok(Records { columns, rows })
}

/// Parses CSV text of numbers; `source` names it in errors.
pub fn parse_table(text: &str, source: &str) -> anyhow::Result<Table> {
    parse_records(text, source)?.to_table(source)
}

/// Reads a numeric CSV file.
pub fn read_table(path: &Path) -> anyhow::Result<Table> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read the table", path.display()))?;
    parse_table(&text, &path.display().to_string())
}

fn missing(what: &str, name: &str, columns: &[String]) -> anyhow::Error {
    anyhow!(
        "{what} has no column `{name}`; its columns are: {}",
        columns.join(", ")
    )
}

impl Records {
    /// Index of column `name`, or an error naming the columns present.
    pub fn index(&self, name: &str) -> anyhow::Result<usize> {
        self.columns
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| missing("the table", name, &self.columns))
    }

    /// The first row whose cells equal the given `(column, value)` pairs.
    pub fn find(&self, keys: &[(&str, &str)]) -> anyhow::Result<&[String]> {
        let idx: Vec<(usize, &str)> = keys
            .iter()
            .map(|(c, v)| Ok((self.index(c)?, *v)))
            .collect::<anyhow::Result<_>>()?;
        self.rows
            .iter()
            .find(|r| idx.iter().all(|(k, v)| r[*k] == *v))
            .map(|r| r.as_slice())
            .ok_or_else(|| anyhow!("no row with {keys:?}"))
    }

    /// The number in column `name` of `row` (a row of this table).
    pub fn number(&self, row: &[String], name: &str) -> anyhow::Result<f64> {
        let k = self.index(name)?;
        row[k]
            .parse()
            .map_err(|_| anyhow!("column `{name}`: `{}` is not a number", row[k]))
    }

    /// Converts every cell to a number (an empty cell is NaN).
    pub fn to_table(&self, source: &str) -> anyhow::Result<Table> {
        let mut rows = Vec::with_capacity(self.rows.len());
        for (r, row) in self.rows.iter().enumerate() {
            let mut vals = Vec::with_capacity(row.len());
            for (c, cell) in row.iter().enumerate() {
                let v = if cell.is_empty() {
                    f64::NAN
                } else {
                    cell.parse().map_err(|_| {
                        anyhow!(
                            "{source}: row {}, column `{}`: `{cell}` is not a number",
                            r + 1,
                            self.columns[c]
                        )
                    })?
                };
                vals.push(v);
            }
            rows.push(vals);
        }
        Ok(Table {
            columns: self.columns.clone(),
            rows,
        })
    }
}

impl Table {
    /// True when the table has column `name`.
    pub fn has(&self, name: &str) -> bool {
        self.columns.iter().any(|c| c == name)
    }

    /// The values of column `name`, or an error naming the missing column and the columns
    /// present.
    pub fn col(&self, name: &str) -> anyhow::Result<Vec<f64>> {
        let k = self
            .columns
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| missing("the table", name, &self.columns))?;
        Ok(self.rows.iter().map(|r| r[k]).collect())
    }

    /// Column `y` against column `x` as points.
    pub fn curve(&self, x: &str, y: &str) -> anyhow::Result<Vec<(f64, f64)>> {
        Ok(self.col(x)?.into_iter().zip(self.col(y)?).collect())
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// True when there is no row.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "# a comment\n  # indented comment\n\nt, a ,b\n0,1,2\n# between\n1,,4\n";

    #[test]
    fn comments_blank_lines_and_header() {
        let t = parse_table(TEXT, "x.csv").unwrap();
        assert_eq!(t.columns, ["t", "a", "b"]);
        assert_eq!(t.len(), 2);
        assert_eq!(t.col("b").unwrap(), [2.0, 4.0]);
        assert!(t.col("a").unwrap()[1].is_nan(), "an empty cell is NaN");
        assert_eq!(t.curve("t", "b").unwrap(), [(0.0, 2.0), (1.0, 4.0)]);
    }

    #[test]
    fn missing_column_names_the_columns_present() {
        let t = parse_table(TEXT, "x.csv").unwrap();
        let e = t.col("oil_yc").unwrap_err().to_string();
        assert!(e.contains("`oil_yc`") && e.contains("t, a, b"), "{e}");
    }

    #[test]
    fn malformed_rows_and_cells_are_errors() {
        let e = parse_table("t,a\n0,1,2\n", "x.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("x.csv:2") && e.contains("3 fields"), "{e}");
        let e = parse_table("t,a\n0,zz\n", "x.csv").unwrap_err().to_string();
        assert!(e.contains("`zz` is not a number"), "{e}");
        assert!(parse_table("# only\n", "x.csv").is_err());
        assert!(parse_table("t,t\n", "x.csv").is_err());
    }

    #[test]
    fn records_find_rows_by_text_keys() {
        let r = parse_records("case,group,v\n1,a,0.5\n1,b,0.7\n2,b,0.9\n", "s.csv").unwrap();
        let row = r.find(&[("case", "1"), ("group", "b")]).unwrap();
        assert_eq!(r.number(row, "v").unwrap(), 0.7);
        assert!(r.find(&[("case", "3")]).is_err());
        assert!(r.find(&[("nope", "3")]).is_err());
    }

    #[test]
    fn nan_and_inf_cells_parse() {
        let t = parse_table("t,a\n0,NaN\n1,inf\n", "x.csv").unwrap();
        let a = t.col("a").unwrap();
        assert!(a[0].is_nan() && a[1].is_infinite());
    }
}
