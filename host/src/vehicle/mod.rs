//! Vehicle models No. 1 and No. 2.
