//! Numbers as a person writes them, and HTML text.

use std::fmt::Write as _;

/// Significant digits of a printed number.
const DIGITS: usize = 6;

/// `v` with six significant digits (`DIGITS`), trailing zeros dropped: `0` for zero (and `−0`),
/// fixed notation from `1e-4` to below `1e6`, else `m e k` (`1.5e-7`, `-2e8`). Never
/// `-0.000000` or `0.000000e0`.
pub fn num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let decimals = (DIGITS as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        let s = trim_zeros(&s);
        if s == "-0" { "0".into() } else { s }
    } else {
        let s = format!("{v:.prec$e}", prec = DIGITS - 1);
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        format!("{}e{e}", trim_zeros(m))
    }
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// A complex number: `a`, `a + bi` or `a − bi` with [`num`]'s digits.
pub fn complex(z: nalgebra::Complex<f64>) -> String {
    if z.im == 0.0 {
        num(z.re)
    } else {
        let sign = if z.im < 0.0 { "−" } else { "+" };
        format!("{} {sign} {}i", num(z.re), num(z.im.abs()))
    }
}

/// Complex numbers as [`complex`] writes them, joined by `, `.
pub fn complex_text(v: &[nalgebra::Complex<f64>]) -> String {
    v.iter().map(|&z| complex(z)).collect::<Vec<_>>().join(", ")
}

/// HTML-escape text.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A matrix as an HTML table with named rows and columns.
pub fn matrix_table(
    m: &nalgebra::DMatrix<f64>,
    row_names: &[String],
    col_names: &[String],
) -> String {
    let mut s = String::from("<table class=\"m\"><tr><th></th>");
    for c in col_names {
        let _ = write!(s, "<th>{}</th>", esc(c));
    }
    s.push_str("</tr>");
    for i in 0..m.nrows() {
        let _ = write!(
            s,
            "<tr><th>{}</th>",
            esc(row_names.get(i).map_or("", |x| x))
        );
        for j in 0..m.ncols() {
            let _ = write!(s, "<td>{}</td>", num(m[(i, j)]));
        }
        s.push_str("</tr>");
    }
    s.push_str("</table>");
    s
}

#[cfg(test)]
mod tests {
    use super::num;

    /// Numbers print as a person writes them: no negative zero, no `0.000000e0`, six
    /// significant digits with trailing zeros dropped.
    #[test]
    fn numbers_read_naturally() {
        assert_eq!(num(0.0), "0");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(1.0), "1");
        assert_eq!(num(-2.5), "-2.5");
        assert_eq!(num(9.81), "9.81");
        assert_eq!(num(1.0 / 3.0), "0.333333");
        assert_eq!(num(-1234.5678), "-1234.57");
        assert_eq!(num(1.5e-7), "1.5e-7");
        assert_eq!(num(-2e8), "-2e8");
        assert_eq!(num(16.666666666666668), "16.6667");
        assert_eq!(num(0.0001), "0.0001");
    }
}
