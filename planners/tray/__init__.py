"""The tray-assembly system's data: the tray cell and its food items."""
