//! Studies (placeholder while the runner lands).
