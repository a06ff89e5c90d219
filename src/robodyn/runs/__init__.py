"""Time series in and out: trajectory tables, windows, derivatives, bags, joint states, streams,
and the writers of τ(t) and of simulated runs."""
