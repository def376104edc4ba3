# The paper's two baseline planners (Sec. IV-C): Herdt et al. 2010 (wmg) and Xiong & Ames 2022
# (hlip), on a shared reduced-model layer (common).
stride_add_subdirectories(common wmg hlip)
