"""Run folders: the append-only event log, the resolved config and the summary."""
