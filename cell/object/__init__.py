"""cell.object"""
