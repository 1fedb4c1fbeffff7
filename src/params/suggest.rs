//! "Did you mean …?": the names nearest to a misspelt one, by edit distance.

/// Levenshtein distance between two strings, by characters.
#[must_use]
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// Up to three of `candidates` nearest to `name` (within a third of its length, at least 2
/// edits; a candidate that contains `name`, or whose last dotted part equals it, counts as near),
/// nearest first.
#[must_use]
pub fn nearest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let limit = (name.chars().count() / 3).max(2);
    let mut scored: Vec<(usize, &str)> = candidates
        .into_iter()
        .filter_map(|c| {
            let last = c.rsplit('.').next().unwrap_or(c);
            let d = edit_distance(name, c).min(edit_distance(name, last));
            let contains = name.len() >= 3 && c.contains(name);
            (d <= limit || contains).then_some((if contains { 0 } else { d }, c))
        })
        .collect();
    scored.sort();
    scored.dedup();
    scored.into_iter().take(3).map(|(_, c)| c).collect()
}

/// `" (did you mean `a`, `b`?)"`, or nothing when no candidate is near.
#[must_use]
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    let near = nearest(name, candidates);
    if near.is_empty() {
        String::new()
    } else {
        format!(
            " (did you mean {}?)",
            near.iter()
                .map(|c| format!("`{c}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_and_suggestions() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        let keys = ["drive.voltage_v", "drive.frequency_hz", "coil.mass_mg"];
        assert_eq!(nearest("drive.voltag_v", keys), ["drive.voltage_v"]);
        assert_eq!(nearest("voltage_v", keys), ["drive.voltage_v"]);
        assert!(nearest("wholly.unrelated", keys).is_empty());
    }
}
