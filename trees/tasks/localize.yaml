# Where the board is: the camera's estimate (LocateBoard), refined by touch (RefineBoard: the
# top face and the housing's sides, configs/touch.yaml), and what a task does when it fails:
# back off, find the board again by touch, and try once more.
# Runnable alone: `rgc run trees/tasks/localize.yaml` localises the board (no trial).
main: localize
trees:
  localize:
    root:
      sequence:
        name: localize
        children:
          - LocateBoard: {name: locate board}
          # the closed fingers are the probe
          - GripperMove: {name: close fingers, params: {width: 0.0}}
          - RefineBoard: {name: refine by touch}
  # after a failed task: let go of what the hand may hold (back where it was), up and away,
  # and find the board by touch afresh (its prior the camera's uncertainty, not the belief's
  # confidence, which the failure puts in doubt)
  relocalize:
    root:
      sequence:
        name: relocalize
        children:
          # open as for a cell (the pads clear of its neighbour); blocked is fine
          - force_success:
              child:
                GripperMove: {name: let go, params: {width: 0.024}}
          - force_success:
              child:
                MoveLinear: {name: back off, params: {axis: z, frame: board, distance: 0.05,
                                                       tolerance: 0.02}}
          - GripperMove: {name: close fingers, params: {width: 0.0}}
          - RefineBoard: {name: refine by touch, params: {start_from: camera}}
  # after a failed insertion with the part still in the fingers: up and out of the hole
  back_off:
    root:
      force_success:
        child:
          MoveLinear: {name: back off, params: {axis: z, frame: board, distance: 0.03,
                                                 tolerance: 0.02}}
