//! Classical global-optimization test functions.
