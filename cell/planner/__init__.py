"""cell.planner"""
