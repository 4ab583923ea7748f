//! Helpers shared by the CLI's integration tests (`mod common;` in each that uses them).

use std::path::Path;

/// The number of files in `dir` whose extension is `ext`.
pub fn files_with_extension(dir: &Path, ext: &str) -> usize {
    std::fs::read_dir(dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == ext)
        })
        .count()
}
