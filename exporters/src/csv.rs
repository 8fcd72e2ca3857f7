//! CSV (UTF-8, comma separated, RFC 4180 quoting) for the schedules.

/// Quotes a field when it holds a comma, a quote or a line break.
pub fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The fields of one record as [`field`] writes them (quotes around a field with a comma,
/// a quote or a line break; a doubled quote inside).
pub fn record(line: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        let last = out.last_mut().expect("a field");
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                chars.next();
                last.push('"');
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(String::new()),
            c => last.push(c),
        }
    }
    out
}

/// A table with a header row, one record per line, `\n` line ends.
pub fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut out = header
        .iter()
        .map(|h| field(h))
        .collect::<Vec<_>>()
        .join(",");
    out.push('\n');
    for r in rows {
        out.push_str(&r.iter().map(|c| field(c)).collect::<Vec<_>>().join(","));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn records_read_back_what_fields_wrote() {
        let fields = ["plain", "a,b", "say \"hi\"", ""];
        let line: Vec<String> = fields.iter().map(|f| super::field(f)).collect();
        assert_eq!(super::record(&line.join(",")), fields);
    }

    #[test]
    fn quotes_only_when_needed() {
        assert_eq!(super::field("M8 x 200"), "M8 x 200");
        assert_eq!(super::field("a,b"), "\"a,b\"");
        assert_eq!(super::field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }
}
