//! The README stays a page a newcomer reads in five minutes, and the documentation's links
//! hold: README.md is at most 300 lines, it shows the test command `.ci/run` runs, and every
//! relative link in README.md and docs/*.md names a file that exists (and, for a `#anchor`
//! into a Markdown page, a heading of that page). Figures are tied to commits or dates, never
//! to a "session N".

use std::collections::HashSet;
use std::fs;
use std::path::{Path, PathBuf};

/// The README's length limit (issue 22: "at most 300 lines").
const MAX_README_LINES: usize = 300;

fn repo_root() -> PathBuf {
    let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    fs::canonicalize(root).unwrap_or_else(|_| root.to_path_buf())
}

fn read(path: &Path) -> String {
    fs::read_to_string(path).unwrap_or_else(|error| panic!("{}: {error}", path.display()))
}

/// README.md and every Markdown page directly under docs/.
fn documentation_pages() -> Vec<PathBuf> {
    let root = repo_root();
    let mut pages = vec![root.join("README.md")];
    let docs = root.join("docs");
    let mut in_docs: Vec<PathBuf> = fs::read_dir(&docs)
        .unwrap_or_else(|error| panic!("{}: {error}", docs.display()))
        .map(|entry| entry.expect("a docs/ entry").path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "md"))
        .collect();
    in_docs.sort();
    pages.extend(in_docs);
    pages
}

/// The lines of a Markdown text outside fenced code blocks, with their line numbers.
fn prose_lines(text: &str) -> Vec<(usize, &str)> {
    let mut in_fence = false;
    let mut lines = Vec::new();
    for (index, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            in_fence = !in_fence;
            continue;
        }
        if !in_fence {
            lines.push((index + 1, line));
        }
    }
    lines
}

/// A line with its inline code spans (`…`) removed, so that code is not read as a link.
fn without_code_spans(line: &str) -> String {
    line.split('`')
        .enumerate()
        .filter(|(index, _)| index % 2 == 0)
        .map(|(_, part)| part)
        .collect::<Vec<_>>()
        .join("")
}

/// The targets of the inline links and images (`[text](target)`, `![alt](target)`) and of
/// the reference definitions (`[label]: target`) of a Markdown text, with their line numbers.
fn link_targets(text: &str) -> Vec<(usize, String)> {
    let mut targets = Vec::new();
    for (number, line) in prose_lines(text) {
        let line = without_code_spans(line);
        let mut rest = line.as_str();
        while let Some(start) = rest.find("](") {
            rest = &rest[start + 2..];
            let end = rest.find(')').unwrap_or(rest.len());
            let target = rest[..end].split_whitespace().next().unwrap_or("");
            targets.push((number, target.trim_matches(['<', '>']).to_string()));
            rest = &rest[end..];
        }
        let trimmed = line.trim_start();
        if let Some(label_end) = trimmed.strip_prefix('[').and_then(|s| s.find("]:")) {
            let target = trimmed[label_end + 3..]
                .split_whitespace()
                .next()
                .unwrap_or("");
            targets.push((number, target.to_string()));
        }
    }
    targets
}

/// GitHub's anchor of a heading: lower case, punctuation dropped, spaces as hyphens.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == ' ' || *c == '-' || *c == '_')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// The anchors of a Markdown text's headings, repeated ones numbered as GitHub numbers them.
fn anchors(text: &str) -> HashSet<String> {
    let mut seen = HashSet::new();
    for (_, line) in prose_lines(text) {
        let hashes = line.chars().take_while(|c| *c == '#').count();
        if hashes == 0 || hashes > 6 || !line[hashes..].starts_with(' ') {
            continue;
        }
        let base = slug(&line[hashes..]);
        let mut anchor = base.clone();
        let mut count = 0;
        while !seen.insert(anchor.clone()) {
            count += 1;
            anchor = format!("{base}-{count}");
        }
    }
    seen
}

/// Whether a link target leaves the repository (a URL or an e-mail address).
fn is_external(target: &str) -> bool {
    ["http://", "https://", "mailto:"]
        .iter()
        .any(|scheme| target.starts_with(scheme))
}

/// The broken links of one page, each as `page:line: target (why)`.
fn broken_links(page: &Path) -> Vec<String> {
    let text = read(page);
    let dir = page.parent().expect("a page has a folder");
    let mut broken = Vec::new();
    for (line, target) in link_targets(&text) {
        if target.is_empty() {
            broken.push(format!("{}:{line}: an empty link", page.display()));
            continue;
        }
        if is_external(&target) {
            continue;
        }
        let (file, anchor) = match target.split_once('#') {
            Some((file, anchor)) => (file, Some(anchor)),
            None => (target.as_str(), None),
        };
        let resolved = if file.is_empty() {
            page.to_path_buf()
        } else {
            dir.join(file)
        };
        if !resolved.exists() {
            broken.push(format!(
                "{}:{line}: {target} (no file {})",
                page.display(),
                resolved.display()
            ));
            continue;
        }
        if let Some(anchor) = anchor {
            let is_markdown = resolved.extension().is_some_and(|ext| ext == "md");
            if is_markdown && !anchors(&read(&resolved)).contains(anchor) {
                broken.push(format!(
                    "{}:{line}: {target} (no heading with the anchor #{anchor} in {})",
                    page.display(),
                    resolved.display()
                ));
            }
        }
    }
    broken
}

#[test]
fn readme_is_at_most_300_lines() {
    let readme = read(&repo_root().join("README.md"));
    let lines = readme.lines().count();
    assert!(
        lines <= MAX_README_LINES,
        "README.md has {lines} lines, more than {MAX_README_LINES}: move the detail to a page \
         under docs/ and link it"
    );
}

#[test]
fn every_relative_link_resolves() {
    let broken: Vec<String> = documentation_pages()
        .iter()
        .flat_map(|page| broken_links(page))
        .collect();
    assert!(broken.is_empty(), "broken links:\n{}", broken.join("\n"));
}

#[test]
fn the_readme_shows_the_command_ci_runs() {
    let root = repo_root();
    let ci = read(&root.join(".ci/run"));
    let command = ci
        .lines()
        .find(|line| line.starts_with("bash scripts/bootstrap.sh"))
        .expect(".ci/run runs scripts/bootstrap.sh");
    let readme = read(&root.join("README.md"));
    let mut in_fence = false;
    let shown = readme.lines().any(|line| {
        if line.trim_start().starts_with("```") {
            in_fence = !in_fence;
            return false;
        }
        in_fence && line == command
    });
    assert!(
        shown,
        "README.md shows no code block line `{command}`, the test command .ci/run runs"
    );
}

#[test]
fn figures_name_commits_or_dates_not_sessions() {
    let mut found = Vec::new();
    for page in documentation_pages() {
        for (number, line) in read(&page).lines().enumerate() {
            let lower = line.to_lowercase();
            let mut rest = lower.as_str();
            while let Some(at) = rest.find("session ") {
                rest = &rest[at + "session ".len()..];
                if rest.starts_with(|c: char| c.is_ascii_digit()) {
                    found.push(format!("{}:{}: {line}", page.display(), number + 1));
                }
            }
        }
    }
    assert!(
        found.is_empty(),
        "name a commit or a date, not a session:\n{}",
        found.join("\n")
    );
}

#[test]
fn the_link_checker_finds_broken_links() {
    let text = "see [a](no-such-page.md), ![b](README.md#no-such-heading), `[c](code.md)`\n\
                ```\n[d](in-a-fence.md)\n```\n[e]: https://example.org\n";
    let targets: Vec<String> = link_targets(text).into_iter().map(|(_, t)| t).collect();
    assert_eq!(
        targets,
        [
            "no-such-page.md",
            "README.md#no-such-heading",
            "https://example.org"
        ]
    );
    assert_eq!(
        slug("From C++: tetherplan's checker in your OMPL program"),
        "from-c-tetherplans-checker-in-your-ompl-program"
    );
    assert!(anchors("# A\n## A\n").contains("a-1"));
    let dir = tempfile::tempdir().expect("a temporary folder");
    let page = dir.path().join("page.md");
    fs::write(
        &page,
        "# Title\n[ok](#title) [bad](#nothing) [gone](gone.md)\n",
    )
    .expect("write a page");
    let broken = broken_links(&page);
    assert_eq!(broken.len(), 2, "{broken:?}");
}
