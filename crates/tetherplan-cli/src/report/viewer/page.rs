//! The HTML around the page data: the markup of the controls, the style, the JavaScript.

/// The packed JavaScript (three.js, OrbitControls, the viewer), as a classic script that
/// sets `window.__tetherplanLib` (made by `build.rs`).
pub const LIBRARY_JS: &str = include_str!(concat!(env!("OUT_DIR"), "/viewer_lib.js"));

/// The file name pages with [`Library::File`] are usually given for [`LIBRARY_JS`].
pub const LIBRARY_FILE: &str = "three-lib.js";

const LOADER_JS: &str = include_str!("../../../../../viewer/src/loader.js");
const STYLE_CSS: &str = include_str!("../../../../../viewer/src/viewer.css");
const BODY_HTML: &str = include_str!("../../../../../viewer/src/body.html");

/// Where a page finds [`LIBRARY_JS`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Library<'a> {
    /// In the page itself: one file that works offline (the library is about 0.6 MB).
    Inline,
    /// In a file at this relative URL (holding [`LIBRARY_JS`]), shared by several pages.
    File(&'a str),
}

use tetherplan::markup::escape;

/// The whole page: `data` is the page data as JSON.
pub(super) fn plan_page(title: &str, data: &str, library: Library<'_>) -> String {
    let library = match library {
        Library::Inline => format!("<script>{LIBRARY_JS}</script>"),
        Library::File(url) => format!("<script src=\"{}\"></script>", escape(url)),
    };
    // `<` only occurs inside JSON strings, where `\u003c` means the same: the data cannot
    // end its script element.
    let data = data.replace('<', "\\u003c");
    format!(
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>\n{STYLE_CSS}</style>\n</head>\n<body>\n{BODY_HTML}\
         {library}\n<script type=\"application/json\" id=\"tetherplan-data\">{data}</script>\n\
         <script>\n{LOADER_JS}</script>\n</body>\n</html>\n",
        escape(title)
    )
}
