"""What each stage needs: selection (reachability), dataflow liveness, stage plans, pruning."""
