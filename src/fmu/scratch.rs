//! The scratch buffer of a get: values computed before any reaches the master's array (a
//! refused call leaves it as it was; the master may pass one array as two arguments), on the
//! stack up to [`STACK`] values, because a get does not allocate (tests/allocation.rs).

/// Values a scratch holds on the stack; a model with more (none of ours) takes the heap.
pub const STACK: usize = 16;

/// A scratch buffer, empty until `slice` asks for one (no allocation below [`STACK`]).
pub struct Scratch {
    stack: [f64; STACK],
    heap: Vec<f64>,
}

impl Scratch {
    /// An unused scratch (neither buffer touched yet; `Vec::new` does not allocate).
    pub fn new() -> Scratch {
        Scratch { stack: [0.0; STACK], heap: Vec::new() }
    }

    /// `n` zeroed values.
    pub fn slice(&mut self, n: usize) -> &mut [f64] {
        if n <= STACK {
            let s = &mut self.stack[..n];
            s.fill(0.0);
            s
        } else {
            self.heap.clear();
            self.heap.resize(n, 0.0);
            &mut self.heap[..]
        }
    }
}

impl Default for Scratch {
    fn default() -> Self {
        Scratch::new()
    }
}
