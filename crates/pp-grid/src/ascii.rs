//! A small ASCII map format for tests and docs.
//!
//! ```text
//! .  free, cost 1            #  @  T  O  W   blocked
//! 1-9  free, cost 1-9        S  G            free (start / goal markers, cost 1)
//! ```
//! One line per row, all rows the same width; `\r` is stripped; a trailing empty line is
//! allowed.

use crate::{Cell2, Grid2, GridError, GridLimits};

impl Grid2 {
    /// Parses the ASCII format (see the [module docs](crate::ascii)).
    ///
    /// # Errors
    /// [`GridError::Parse`] naming `<ascii>`, the line and the character for an unknown
    /// character, a ragged row or an empty text (or first row).
    ///
    /// ```
    /// use pp_grid::{Cell2, Grid2};
    /// let g = Grid2::from_ascii("..#\n.3.\n").unwrap();
    /// assert_eq!((g.width(), g.height()), (3, 2));
    /// assert!(g.is_blocked(Cell2::new(2, 0)));
    /// assert_eq!(g.cost(Cell2::new(1, 1)), 3);
    /// assert!(Grid2::from_ascii("..\n.\n").is_err());
    /// ```
    pub fn from_ascii(text: &str) -> Result<Grid2, GridError> {
        Self::from_ascii_named(text, "<ascii>", GridLimits::DEFAULT)
    }

    /// Parses the ASCII format, naming `file` in errors and refusing grids past `limits`.
    ///
    /// # Errors
    /// As [`Grid2::from_ascii`], plus [`GridError::LimitExceeded`] past `limits`.
    ///
    /// ```
    /// let e = pp_grid::Grid2::from_ascii_named(".x\n", "m.txt", Default::default()).unwrap_err();
    /// assert_eq!(e.to_string(), "m.txt:1: unexpected character 'x' at column 2 (expected one of . # @ T O W S G 1-9)");
    /// ```
    pub fn from_ascii_named(text: &str, file: &str, limits: GridLimits) -> Result<Grid2, GridError> {
        let rows: Vec<&str> = text.lines().map(|l| l.trim_end_matches('\r')).collect();
        let rows: &[&str] = match rows.iter().rposition(|r| !r.is_empty()) {
            Some(last) => &rows[..=last],
            None => &[],
        };
        let height = rows.len();
        let width = rows.first().map_or(0, |r| r.chars().count());
        if width == 0 {
            return Err(GridError::parse(file, 1, "expected at least one row of cells, found an empty first row"));
        }
        let dims = [width as u64, height as u64];
        limits.check_in_file(&dims, file, height)?;
        let too_wide = || GridError::parse(file, 1, format!("row has {width} cells, more than {}", u32::MAX));
        let mut grid = Grid2::with_limits(
            u32::try_from(width).map_err(|_| too_wide())?,
            u32::try_from(height).map_err(|_| too_wide())?,
            limits,
        )?;
        for (y, row) in rows.iter().enumerate() {
            let n = row.chars().count();
            if n != width {
                return Err(GridError::parse(
                    file,
                    y + 1,
                    format!("row has {n} cells, expected {width} like the first row"),
                ));
            }
            for (x, ch) in row.chars().enumerate() {
                let cell = Cell2::new(x as u32, y as u32);
                match ch {
                    '.' | 'S' | 'G' => {}
                    '#' | '@' | 'T' | 'O' | 'W' => grid.set_blocked(cell, true),
                    '1'..='9' => {
                        let c = ch as u8 - b'0';
                        if c != 1 {
                            grid.set_cost(cell, c)?;
                        }
                    }
                    _ => {
                        return Err(GridError::parse(
                            file,
                            y + 1,
                            format!(
                                "unexpected character {ch:?} at column {} (expected one of . # @ T O W S G 1-9)",
                                x + 1
                            ),
                        ));
                    }
                }
            }
        }
        Ok(grid)
    }

    /// Reads an ASCII map file (at most `limits.max_file_bytes`), naming it in errors.
    ///
    /// # Errors
    /// [`GridError::Io`] when unreadable (or a device), [`GridError::LimitExceeded`] for a
    /// file past the length limit, otherwise as [`Grid2::from_ascii_named`].
    ///
    /// ```
    /// let path = std::env::temp_dir().join("pp_grid_doc_read.txt");
    /// std::fs::write(&path, "..#\n...\n").unwrap();
    /// let g = pp_grid::Grid2::read_ascii(&path, Default::default()).unwrap();
    /// assert_eq!((g.width(), g.height(), g.n_blocked()), (3, 2, 1));
    /// assert!(pp_grid::Grid2::read_ascii(std::path::Path::new("/dev/zero"), Default::default()).is_err());
    /// ```
    pub fn read_ascii(path: &std::path::Path, limits: GridLimits) -> Result<Grid2, GridError> {
        let text = crate::files::read_text(path, limits)?;
        Self::from_ascii_named(&text, &path.to_string_lossy(), limits)
    }

    /// Writes the ASCII format: `#` blocked, `.` cost 1, the digit for costs 2..=9 and `+`
    /// for costs above 9 (which [`Grid2::from_ascii`] does not read back).
    ///
    /// ```
    /// let text = "..#\n.3.\n";
    /// assert_eq!(pp_grid::Grid2::from_ascii(text).unwrap().to_ascii(), text);
    /// ```
    #[must_use]
    pub fn to_ascii(&self) -> String {
        let mut s = String::with_capacity((self.width() as usize + 1) * self.height() as usize);
        for y in 0..self.height() {
            for x in 0..self.width() {
                let c = Cell2::new(x, y);
                s.push(if self.is_blocked(c) {
                    '#'
                } else {
                    match self.cost(c) {
                        1 => '.',
                        k @ 2..=9 => (b'0' + k) as char,
                        _ => '+',
                    }
                });
            }
            s.push('\n');
        }
        s
    }
}
