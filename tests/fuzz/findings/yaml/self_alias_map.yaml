name: &x {a: *x}
