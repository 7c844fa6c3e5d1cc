# A decluttering order for a served declutter cell (config/tasks/declutter.yaml):
# scoopcell ctl start config/orders/declutter_table.yaml --cell-id declutter1 --connect tcp/127.0.0.1:7448
order:
  max_actions: 30
  max_failures_in_row: 10
