//! Failure messages that group identical causes with a count ("1,869 grasps: the wrist hits
//! the table"), instead of repeating one cause per grasp, motion or node.

use std::collections::BTreeMap;

/// `n` with a comma between thousands: `1869` → `"1,869"`.
///
/// ```
/// assert_eq!(tetherplan::causes::thousands(1869), "1,869");
/// assert_eq!(tetherplan::causes::thousands(12), "12");
/// assert_eq!(tetherplan::causes::thousands(1_000_000), "1,000,000");
/// ```
pub fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// Identical causes with how often each occurred, the most frequent first (ties in the order
/// of first occurrence).
pub fn counted(causes: impl IntoIterator<Item = String>) -> Vec<(usize, String)> {
    let mut first_seen: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for (i, cause) in causes.into_iter().enumerate() {
        first_seen.entry(cause).or_insert((0, i)).0 += 1;
    }
    let mut counted: Vec<(usize, usize, String)> = first_seen
        .into_iter()
        .map(|(cause, (count, first))| (count, first, cause))
        .collect();
    counted.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
    counted
        .into_iter()
        .map(|(n, _, cause)| (n, cause))
        .collect()
}

/// The causes grouped, one `"COUNT NOUN: cause"` per distinct cause (the singular `noun`
/// for a count of 1, else `nouns`), joined by `"; "`, the most frequent first.
///
/// ```
/// let causes = ["wrist hits table", "no IK", "wrist hits table"].map(String::from);
/// assert_eq!(
///     tetherplan::causes::grouped(causes, "grasp", "grasps"),
///     "2 grasps: wrist hits table; 1 grasp: no IK"
/// );
/// ```
pub fn grouped(causes: impl IntoIterator<Item = String>, noun: &str, nouns: &str) -> String {
    counted(causes)
        .into_iter()
        .map(|(n, cause)| {
            format!(
                "{} {}: {cause}",
                thousands(n),
                if n == 1 { noun } else { nouns }
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// As [`grouped`], for causes that each belong to a named item (a motion, a node): a cause
/// met once reads `"ITEM: cause"`, one met `n > 1` times `"n NOUNS: cause (first: ITEM)"`.
///
/// ```
/// let failures = [("left reach", "no IK"), ("right reach", "no IK"), ("handover", "θ")]
///     .map(|(a, b)| (a.to_string(), b.to_string()));
/// assert_eq!(
///     tetherplan::causes::grouped_items(failures, "motions"),
///     "2 motions: no IK (first: left reach); handover: θ"
/// );
/// ```
pub fn grouped_items(items: impl IntoIterator<Item = (String, String)>, nouns: &str) -> String {
    let items: Vec<(String, String)> = items.into_iter().collect();
    counted(items.iter().map(|(_, cause)| cause.clone()))
        .into_iter()
        .map(|(n, cause)| {
            let first = items
                .iter()
                .find(|(_, c)| *c == cause)
                .map_or("", |(item, _)| item.as_str());
            if n == 1 {
                format!("{first}: {cause}")
            } else {
                format!("{} {nouns}: {cause} (first: {first})", thousands(n))
            }
        })
        .collect::<Vec<_>>()
        .join("; ")
}
