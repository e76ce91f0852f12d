//! RAC agents (twin-Q actor-critic over any regularizer): filled in by issue 4; nothing here yet.
