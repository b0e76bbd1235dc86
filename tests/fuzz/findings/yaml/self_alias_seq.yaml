name: &x [*x]
