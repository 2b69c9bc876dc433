//! CSV as Mechanical Turk reads and writes it (RFC 4180): comma-separated, fields with commas,
//! quotes or line breaks in double quotes, a quote inside doubled, CRLF or LF line ends, and an
//! optional UTF-8 byte-order mark (spreadsheet exports add one).

/// Why a CSV file cannot be read. Rows are 1-based and count the header.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum CsvError {
    #[error("row {row}: a quoted field is never closed")]
    Unclosed { row: usize },
    #[error("row {row}: text after a closing quote (write a quote inside a field as \"\")")]
    AfterQuote { row: usize },
    #[error("the file is not UTF-8 text")]
    NotUtf8,
    #[error("the file is empty: expected a header row")]
    Empty,
    #[error("row {row} has {got} fields but the header has {expected}")]
    Width {
        row: usize,
        got: usize,
        expected: usize,
    },
}

/// Parses every record. Blank lines between records are skipped.
pub fn parse(bytes: &[u8]) -> Result<Vec<(usize, Vec<String>)>, CsvError> {
    let text = std::str::from_utf8(bytes).map_err(|_| CsvError::NotUtf8)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut rows = Vec::new();
    let mut chars = text.chars().peekable();
    let mut row = 1usize;
    let mut start_row = 1usize;
    let mut field = String::new();
    let mut record: Vec<String> = Vec::new();
    let mut quoted = false;
    let mut after_quote = false;
    let mut any = false;
    while let Some(c) = chars.next() {
        if quoted {
            if c == '"' {
                if chars.peek() == Some(&'"') {
                    chars.next();
                    field.push('"');
                } else {
                    quoted = false;
                    after_quote = true;
                }
            } else {
                if c == '\n' {
                    row += 1;
                }
                field.push(c);
            }
            continue;
        }
        match c {
            '"' if field.is_empty() && !after_quote => {
                quoted = true;
                any = true;
            }
            ',' => {
                record.push(std::mem::take(&mut field));
                after_quote = false;
                any = true;
            }
            '\r' if chars.peek() == Some(&'\n') => {}
            '\n' | '\r' => {
                if any || !field.is_empty() {
                    record.push(std::mem::take(&mut field));
                    rows.push((start_row, std::mem::take(&mut record)));
                }
                after_quote = false;
                any = false;
                row += 1;
                start_row = row;
            }
            _ if after_quote => return Err(CsvError::AfterQuote { row }),
            _ => {
                field.push(c);
                any = true;
            }
        }
    }
    if quoted {
        return Err(CsvError::Unclosed { row: start_row });
    }
    if any || !field.is_empty() {
        record.push(field);
        rows.push((start_row, record));
    }
    Ok(rows)
}

/// A CSV file with a header row: records as maps from column name to value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Table {
    pub header: Vec<String>,
    /// (row number, fields in header order).
    pub rows: Vec<(usize, Vec<String>)>,
}

impl Table {
    pub fn parse(bytes: &[u8]) -> Result<Table, CsvError> {
        let mut rows = parse(bytes)?.into_iter();
        let (_, header) = rows.next().ok_or(CsvError::Empty)?;
        let header: Vec<String> = header.into_iter().map(|h| h.trim().to_string()).collect();
        let mut out = Vec::new();
        for (row, fields) in rows {
            if fields.len() != header.len() {
                return Err(CsvError::Width {
                    row,
                    got: fields.len(),
                    expected: header.len(),
                });
            }
            out.push((row, fields));
        }
        Ok(Table { header, rows: out })
    }

    /// The index of a column.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
}

/// Quotes a field when it needs it.
pub fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) || s.starts_with(' ') || s.ends_with(' ') {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Writes rows (the first is the header) with CRLF line ends.
pub fn write(rows: &[Vec<String>]) -> String {
    let mut out = String::new();
    for r in rows {
        let line: Vec<String> = r.iter().map(|f| field(f)).collect();
        out.push_str(&line.join(","));
        out.push_str("\r\n");
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_fields_round_trip() {
        let rows = vec![
            vec!["a".to_string(), "b,c".into(), "say \"hi\"".into()],
            vec!["line\nbreak".into(), "".into(), " padded ".into()],
        ];
        let text = write(&rows);
        let back: Vec<Vec<String>> = parse(text.as_bytes())
            .unwrap()
            .into_iter()
            .map(|(_, r)| r)
            .collect();
        assert_eq!(back, rows);
    }

    #[test]
    fn mturk_style_files_parse() {
        let text = "\u{feff}\"HITId\",\"WorkerId\",\"Answer.q01\"\r\n\"3X\",\"W1\",\"A\"\r\n\r\n\"3Y\",\"W2\",\"\"\n";
        let t = Table::parse(text.as_bytes()).unwrap();
        assert_eq!(t.header, vec!["HITId", "WorkerId", "Answer.q01"]);
        assert_eq!(t.rows.len(), 2);
        assert_eq!(t.rows[1], (4, vec!["3Y".into(), "W2".into(), "".into()]));
        assert_eq!(t.column("WorkerId"), Some(1));
    }

    #[test]
    fn broken_files_name_the_row() {
        assert_eq!(
            parse(b"a,b\n\"open,c\n").unwrap_err(),
            CsvError::Unclosed { row: 2 }
        );
        assert_eq!(
            parse(b"a,\"b\"x\n").unwrap_err(),
            CsvError::AfterQuote { row: 1 }
        );
        assert_eq!(
            Table::parse(b"a,b\n1,2,3\n").unwrap_err(),
            CsvError::Width {
                row: 2,
                got: 3,
                expected: 2
            }
        );
        assert_eq!(parse(b"\xff\xfe").unwrap_err(), CsvError::NotUtf8);
    }
}
