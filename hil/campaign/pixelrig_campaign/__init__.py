"""pixelrig_campaign: HIL test campaigns. Brings the rig up on a CAN bus (sim_bridge, cage_node,
fsw, the ground link and recorder, bus_log, rosbag), flies a scenario, judges it against its
pass criteria and writes a report; many runs on a local pool or a Dask cluster. See
hil/campaign/README.md."""
