"""cell.grasp"""
