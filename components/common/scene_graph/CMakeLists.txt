# scene graph library
