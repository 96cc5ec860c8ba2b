# Parameters of every hex module node (orienter_nodes/nodes/hex_module_node.py); '/**' matches
# all module nodes of a host process. module_id is set by the host from --first-id/--count.
/**:
  ros__parameters:
    log_decisions: false
