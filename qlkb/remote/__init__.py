"""The levels as separate processes: the UDP protocol, the decision server and the reactive client."""
