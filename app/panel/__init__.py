"""The operator panel: a web page that shows a cell live over zenoh and sends it ``ctl``'s commands."""
