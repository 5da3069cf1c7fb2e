//! Escaping text for HTML and XML.

/// `text` with `&`, `<`, `>`, `"` and `'` escaped, safe in HTML and XML text and in quoted
/// attribute values.
///
/// ```
/// assert_eq!(tetherplan::markup::escape("a<b & \"c\" 'd'"), "a&lt;b &amp; &quot;c&quot; &#39;d&#39;");
/// ```
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}
