//! Workspace sampling of each fingertip.
