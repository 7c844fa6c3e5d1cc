"""The tray-assembly system (thesis ch. 8): its run, service, trials and task files."""
