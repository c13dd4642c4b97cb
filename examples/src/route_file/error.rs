//! The route reader's error type.

use std::fmt;
use std::path::PathBuf;

/// Where in a file a problem is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Place {
    /// An RPL data row: its line in the file (the header is line 1) and, for a cell, the
    /// column's header name.
    Rpl {
        /// Line in the file, from 1.
        line: u64,
        /// The column, if the problem is one cell.
        column: Option<String>,
    },
    /// A GeoJSON position: which line string (0 for a `LineString`) and which position in it,
    /// both from 0.
    GeoJson {
        /// Line string index.
        line_string: usize,
        /// Position index within it.
        position: usize,
    },
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Rpl {
                line,
                column: Some(c),
            } => write!(f, "line {line}, column `{c}`"),
            Self::Rpl { line, column: None } => write!(f, "line {line}"),
            Self::GeoJson {
                line_string,
                position,
            } => write!(f, "line string {line_string}, position {position}"),
        }
    }
}

/// Why a route file was rejected.
#[derive(Debug)]
#[non_exhaustive]
pub enum RouteFileError {
    /// The file could not be read.
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The file's extension names no format this reader knows.
    UnknownFormat {
        /// The file.
        path: PathBuf,
    },
    /// The CSV itself is malformed (a row with the wrong number of cells, bad UTF-8).
    Csv {
        /// Line of the problem, if known.
        line: Option<u64>,
        /// The CSV reader's description.
        message: String,
    },
    /// A required RPL column is absent from the header row.
    MissingColumn {
        /// The column's name.
        column: &'static str,
    },
    /// Two header cells name the same known column.
    DuplicateColumn {
        /// The column's name.
        column: &'static str,
    },
    /// A cell could not be read as what its column holds.
    BadCell {
        /// Line and column.
        place: Place,
        /// The cell as written.
        value: String,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A coordinate is NaN or out of range (the library's verdict).
    Coordinate {
        /// Where.
        place: Place,
        /// Why.
        source: cable_frame::Error,
    },
    /// A point coincides with the one before it (within [`COINCIDENT_M`](super::COINCIDENT_M)).
    RepeatedPoint {
        /// The second of the two points.
        place: Place,
    },
    /// The kilometre post decreases from the previous point.
    KpDecreases {
        /// The point whose KP is below its predecessor's.
        place: Place,
    },
    /// The route has fewer than two points.
    TooFewPoints {
        /// How many it has.
        count: usize,
    },
    /// The file is not valid GeoJSON.
    GeoJson {
        /// The GeoJSON parser's description.
        message: String,
    },
    /// The GeoJSON holds no line geometry, or more than one.
    NotOneLine {
        /// What was found instead.
        found: String,
    },
    /// The route cannot be projected (too wide for one projection).
    Projection(cable_frame::Error),
}

impl fmt::Display for RouteFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io { path, source } => write!(f, "cannot read {}: {source}", path.display()),
            Self::UnknownFormat { path } => write!(
                f,
                "{}: unknown route format (expected .csv, .geojson or .json)",
                path.display()
            ),
            Self::Csv {
                line: Some(line),
                message,
            } => write!(f, "line {line}: malformed CSV: {message}"),
            Self::Csv {
                line: None,
                message,
            } => write!(f, "malformed CSV: {message}"),
            Self::MissingColumn { column } => {
                write!(f, "the header row has no `{column}` column")
            }
            Self::DuplicateColumn { column } => {
                write!(f, "the header row names the `{column}` column twice")
            }
            Self::BadCell {
                place,
                value,
                reason,
            } => write!(f, "{place}: cannot read {value:?}: {reason}"),
            Self::Coordinate { place, source } => write!(f, "{place}: {source}"),
            Self::RepeatedPoint { place } => {
                write!(f, "{place}: the point repeats the one before it")
            }
            Self::KpDecreases { place } => {
                write!(f, "{place}: the KP is lower than the previous point's")
            }
            Self::TooFewPoints { count } => {
                write!(f, "a route needs at least two points, the file has {count}")
            }
            Self::GeoJson { message } => write!(f, "invalid GeoJSON: {message}"),
            Self::NotOneLine { found } => write!(
                f,
                "expected one LineString or MultiLineString, found {found}"
            ),
            Self::Projection(e) => write!(f, "cannot project the route: {e}"),
        }
    }
}

impl std::error::Error for RouteFileError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::Coordinate { source, .. } | Self::Projection(source) => Some(source),
            _ => None,
        }
    }
}
