"""The tray-assembly system (thesis ch. 8): its machine as data, executor and skills."""
