//! Nothing of its own: the check is `tests/tracker_from_file.rs`.
