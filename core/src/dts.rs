//! Directed Tabu Search (Hedar & Fukushima 2006) as an ask/tell state machine.
