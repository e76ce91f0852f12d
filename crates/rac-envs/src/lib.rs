//! Gymnasium-style environments (MuJoCo, MinAtar, classic control): filled in by issue 3; nothing here yet.
